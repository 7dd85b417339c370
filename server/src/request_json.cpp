#include "apm/server/request_json.hpp"

#include <string_view>
#include <vector>

#include "apm/json/field_reader.hpp"
#include "apm/json/parse.hpp"

namespace apm::server {
namespace {

using apm::json::ErrorKind;
using apm::json::FieldReader;

// Where a parse error or a body that is not an object happened (the body has no field name).
constexpr const char* kBody = "request body";

}  // namespace

ApiError toApiError(const apm::json::JsonError& e) {
  if (e.kind() == ErrorKind::OutOfRange) return ApiError(422, "out_of_range", e.what(), e.field());
  if (e.field().empty()) return ApiError(400, "bad_request", std::string(kBody) + ": " + e.detail());
  // A document that does not parse names its context ("request body"), or the value it broke at.
  if (e.kind() == ErrorKind::Malformed)
    return ApiError(400, "bad_request", e.what(), e.field() == kBody ? std::string() : e.field());
  return ApiError(400, "bad_request", e.what(), e.field());
}

nlohmann::json parseBody(const std::string& body) {
  return readingRequest([&] { return apm::json::parse(body, kBody); });
}

nlohmann::json parseBodyObject(const std::string& body, std::initializer_list<const char*> known) {
  return readingRequest([&] {
    nlohmann::json j = apm::json::parse(body, kBody);
    FieldReader r(j, "");  // fields named as the client wrote them: "seed", not "body.seed"
    r.only(std::vector<std::string_view>(known.begin(), known.end()));
    return j;
  });
}

std::string requiredString(const nlohmann::json& object, const char* field,
                           const std::string& context) {
  return readingRequest([&] { return FieldReader(object, context).required(field).string(); });
}

std::int64_t requiredInteger(const nlohmann::json& object, const char* field, std::int64_t lo,
                             std::int64_t hi, const std::string& context) {
  return readingRequest(
      [&] { return FieldReader(object, context).required(field).integer(lo, hi); });
}

}  // namespace apm::server
