#include "apm/server/request_target.hpp"

#include "apm/server/api_error.hpp"
#include "apm/server/router.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

[[noreturn]] void refuse(const std::string& why, std::string_view target) {
  throw ApiError(400, "bad_request", why + " in '" + echoText(target) + "'");
}

bool hasEscapeOf(std::string_view encoded, std::string_view hex_lower) {
  for (std::size_t i = 0; i + 2 < encoded.size(); ++i)
    if (encoded[i] == '%' && (encoded[i + 1] | 0x20) == hex_lower[0] &&
        (encoded[i + 2] | 0x20) == hex_lower[1])
      return true;
  return false;
}

}  // namespace

RequestTarget parseRequestTarget(std::string_view target) {
  const std::size_t q = target.find('?');
  const std::string_view encoded_path = target.substr(0, q);
  if (encoded_path.empty() || encoded_path.front() != '/') refuse("the path must start with '/'", target);
  if (hasEscapeOf(encoded_path, "00") || encoded_path.find('\0') != std::string_view::npos)
    refuse("a NUL byte", target);
  // A decoded '/' or '\' would make one segment look like two: a route or a folder it is not.
  if (hasEscapeOf(encoded_path, "2f") || hasEscapeOf(encoded_path, "5c"))
    refuse("an encoded path separator (%2F or %5C)", target);
  RequestTarget out;
  try {
    out.path = percentDecode(std::string(encoded_path), false);
    if (q != std::string_view::npos) out.query = parseQuery(std::string(target.substr(q + 1)));
  } catch (const ApiError&) {
    refuse("a malformed percent escape", target);
  }
  if (!isValidUtf8(out.path)) refuse("a path that is not UTF-8", target);
  for (const auto& [key, value] : out.query)
    if (!isValidUtf8(key) || !isValidUtf8(value)) refuse("a query that is not UTF-8", target);
  return out;
}

}  // namespace apm::server
