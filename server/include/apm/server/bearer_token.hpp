#pragma once
// The server's token as a client presents it: "Authorization: Bearer <token>" on any request,
// or "access_token=<token>" in the query where a browser cannot set a header (a GET or HEAD for
// an <img> or a download link, the WebSocket upgrade). Compared in constant time.
#include <map>
#include <string>
#include <string_view>

namespace apm::server {

// Whether a and b are equal, in time that depends on their lengths only.
[[nodiscard]] bool constantTimeEqual(std::string_view a, std::string_view b);

// Whether the request presents `token` (which must not be empty); the query counts only when
// `query_allowed`.
[[nodiscard]] bool tokenPresented(const std::string& token, std::string_view authorization,
                                  const std::map<std::string, std::string>& query,
                                  bool query_allowed);

}  // namespace apm::server
