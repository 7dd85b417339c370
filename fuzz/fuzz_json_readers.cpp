// JSON readers: the input's first byte chooses a reader (json_readers.hpp), the rest is the
// document it reads, parsed as outside input is (apm::json::parse, nesting-limited). The readers:
// every config struct io/ reads (the planner's and policies' configs, camera, TSDF, navigation
// map, the learnt detector's) and the server's request-body readers (request_json.hpp; the
// episode and sweep bodies' readers run behind their routes in fuzz_http_request). Invariants: a
// reader returns or throws its documented type (apm::json::JsonError for io/, ApiError for the
// server; anything else escapes and is a crash), and its error's text goes into the server's JSON
// error answer (errorBody), which parses.
#include <cstddef>
#include <cstdint>
#include <string>

#include "apm/json/json_error.hpp"
#include "apm/server/api_error.hpp"
#include "fuzz_check.hpp"
#include "json_readers.hpp"

namespace {

void checkErrorText(const std::string& code, const std::string& message, const std::string& field) {
  (void)apm::fuzz::requireJson(apm::server::errorBody(code, message, field),
                               "the error's JSON answer parses");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& readers = apm::fuzz::jsonReaders();
  const apm::fuzz::JsonReader& reader = readers[data[0] % readers.size()];
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    reader.read(text);
  } catch (const apm::server::ApiError& e) {
    apm::fuzz::check(reader.server_side, "an io/ reader throws JsonError, not ApiError", e.what());
    checkErrorText(e.code(), e.what(), e.field());
  } catch (const apm::json::JsonError& e) {
    apm::fuzz::check(!reader.server_side, "a server reader throws ApiError, not JsonError", e.what());
    checkErrorText("bad_config", e.what(), e.field());
  }
  return 0;
}
