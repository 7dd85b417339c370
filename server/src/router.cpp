#include "apm/server/router.hpp"

#include <exception>
#include <sstream>

#include "apm/server/api_error.hpp"
#include "apm/server/bearer_token.hpp"
#include "apm/server/request_json.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '/'))
    if (!part.empty()) out.push_back(part);
  return out;
}

bool isCapture(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '{' && segment.back() == '}';
}

bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& path,
             std::map<std::string, std::string>& params) {
  if (pattern.size() != path.size()) return false;
  std::map<std::string, std::string> captured;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (isCapture(pattern[i]))
      captured[pattern[i].substr(1, pattern[i].size() - 2)] = path[i];
    else if (pattern[i] != path[i])
      return false;
  }
  params = std::move(captured);
  return true;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Response errorResponse(int status, const std::string& code, const std::string& message,
                       const std::string& field = {}) {
  return {status, "application/json", errorBody(code, message, field)};
}

}  // namespace

std::string percentDecode(const std::string& s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%') {
      const int hi = i + 2 < s.size() ? hexValue(s[i + 1]) : -1;
      const int lo = i + 2 < s.size() ? hexValue(s[i + 2]) : -1;
      if (hi < 0 || lo < 0)
        throw ApiError(400, "bad_request", "malformed percent escape in '" + echoText(s) + "'");
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += (plus_is_space && s[i] == '+') ? ' ' : s[i];
    }
  }
  return out;
}

std::map<std::string, std::string> parseQuery(const std::string& query) {
  std::map<std::string, std::string> out;
  std::string pair;
  std::istringstream in(query);
  while (std::getline(in, pair, '&')) {
    if (pair.empty()) continue;
    const auto eq = pair.find('=');
    const std::string key = percentDecode(pair.substr(0, eq), true);
    out[key] = eq == std::string::npos ? "" : percentDecode(pair.substr(eq + 1), true);
  }
  return out;
}

void Router::add(const std::string& method, const std::string& pattern, Handler handler,
                 Access access) {
  routes_.push_back({method, splitPath(pattern), pattern, std::move(handler), access});
}

Response Router::dispatch(Request request, const std::string& token) const {
  const std::vector<std::string> path = splitPath(request.path);
  std::string allowed;
  for (const Route& route : routes_) {
    std::map<std::string, std::string> params;
    if (!matches(route.segments, path, params)) continue;
    if (route.method != request.method) {
      allowed += (allowed.empty() ? "" : ", ") + route.method;
      continue;
    }
    const bool query_allowed = request.method == "GET" || request.method == "HEAD";
    if (route.access == Access::Token && !token.empty() &&
        !tokenPresented(token, request.authorization, request.query, query_allowed))
      return errorResponse(401, "unauthorized",
                           query_allowed ? "this endpoint needs 'Authorization: Bearer <token>' "
                                           "or '?access_token=<token>'"
                                         : "this endpoint needs 'Authorization: Bearer <token>'");
    request.params = std::move(params);
    try {
      return route.handler(request);
    } catch (const ApiError& e) {
      return errorResponse(e.status(), e.code(), e.what(), e.field());
    } catch (const apm::json::JsonError& e) {
      // Input a handler read without readingRequest(): still the client's mistake, not ours.
      const ApiError api = toApiError(e);
      return errorResponse(api.status(), api.code(), api.what(), api.field());
    } catch (const std::exception& e) {
      return errorResponse(500, "internal", std::string("internal error: ") + e.what());
    } catch (...) {
      return errorResponse(500, "internal", "internal error");
    }
  }
  if (!allowed.empty())
    return errorResponse(405, "method_not_allowed",
                         echoText(request.method, 16) + " is not allowed on " +
                             echoText(request.path) + " (allowed: " + allowed + ")");
  return errorResponse(404, "not_found", "no endpoint " + echoText(request.path));
}

std::vector<std::pair<std::string, std::string>> Router::routes() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Route& r : routes_) out.emplace_back(r.method, r.pattern);
  return out;
}

}  // namespace apm::server
