#include "apm/server/http_answer.hpp"

#include <cctype>
#include <iterator>
#include <string_view>
#include <vector>

#include <boost/asio/error.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "apm/server/bearer_token.hpp"
#include "apm/server/static_files.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

constexpr std::uint32_t kHeaderLimitBytes = 16 * 1024;

std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }

bool isApi(const std::string& path) { return path == "/api" || path.rfind("/api/", 0) == 0; }

// "application/json", with any parameters ("; charset=utf-8") and in any case.
bool isJson(std::string_view content_type) {
  std::string type(content_type.substr(0, content_type.find(';')));
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.pop_back();
  for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return type == "application/json";
}

std::optional<std::string> singleHeader(const http::request_header<>& req, http::field name,
                                        const char* spelled) {
  const auto [first, last] = req.equal_range(name);
  if (first == last) return std::nullopt;
  if (std::next(first) != last)
    throw ApiError(400, "bad_request", std::string("the request gives ") + spelled + " twice");
  return std::string(first->value());
}

// Throws ApiError for a foreign Host or Origin, a target no route or file can mean, a body that
// is not JSON.
RequestTarget checkHead(const SitePolicy& site, const HttpRequestParser& parser) {
  const auto& req = parser.get();
  std::vector<std::string_view> hosts;
  for (auto [it, end] = req.equal_range(http::field::host); it != end; ++it) hosts.push_back(sv(it->value()));
  const std::string host = site.checkHost(hosts);
  RequestTarget target = parseRequestTarget(sv(req.target()));
  site.checkOrigin(sv(req.method_string()), beast::websocket::is_upgrade(req),
                   singleHeader(req, http::field::origin, "Origin"), host);
  const bool has_body = req.chunked() || parser.content_length().value_or(0) > 0;
  if (has_body && isApi(target.path)) {
    const auto type = singleHeader(req, http::field::content_type, "Content-Type");
    if (!type || !isJson(*type))
      throw ApiError(415, "unsupported_media_type",
                     "a request body must be JSON, sent with 'Content-Type: application/json'");
  }
  return target;
}

// The API's router, or a static file from the web folder (the built-in page without one).
Response route(const HttpAnswerContext& c, const HttpRequest& raw, const RequestTarget& target) {
  Request r;
  r.method = std::string(raw.method_string());
  r.path = target.path;
  r.query = target.query;
  r.body = raw.body();
  if (const auto it = raw.find(http::field::authorization); it != raw.end())
    r.authorization = std::string(it->value());
  if (isApi(r.path)) return c.router.dispatch(std::move(r), c.config.token);
  if (c.serves_web_socket && r.path == kWebSocketPath)
    return refusal(426, "upgrade_required", "/ws is a WebSocket endpoint: send an Upgrade request");
  if (r.method != "GET" && r.method != "HEAD")
    return refusal(405, "method_not_allowed", r.method + " is not allowed on static files");
  if (c.config.web_dir.empty()) {
    if (r.path == "/" || r.path == "/index.html") return builtinIndexPage();
    return refusal(404, "not_found", "no file " + echoText(r.path));
  }
  return serveStatic(c.config.web_dir, r.path);
}

}  // namespace

void limitRequestParser(HttpRequestParser& parser, std::size_t body_limit_bytes) {
  parser.body_limit(body_limit_bytes);
  parser.header_limit(kHeaderLimitBytes);
}

std::optional<Response> refuseRequestHead(const HttpAnswerContext& c, const HttpRequestParser& parser,
                                          RequestTarget& target) {
  try {
    target = checkHead(c.site, parser);
    return std::nullopt;
  } catch (const ApiError& e) {
    return refusal(e);
  } catch (...) {
    return internalError();
  }
}

Response answerRequest(const HttpAnswerContext& c, const HttpRequest& request,
                       const RequestTarget& target) noexcept {
  try {
    return route(c, request, target);
  } catch (...) {  // the router answers its handlers' throws; this is for everything else
    return internalError();
  }
}

std::optional<Response> refuseUpgrade(const HttpAnswerContext& c, const HttpRequest& request,
                                      const RequestTarget& target, bool closing) {
  if (target.path != kWebSocketPath || !c.serves_web_socket)
    return refusal(404, "not_found", "no WebSocket endpoint at " + echoText(target.path));
  if (closing) return refusal(503, "shutting_down", "the server is shutting down");
  const std::string& token = c.config.token;
  const auto auth = request.find(http::field::authorization);
  if (!token.empty() &&
      !tokenPresented(token, auth == request.end() ? std::string_view() : sv(auth->value()),
                      target.query, /*query_allowed=*/true))
    return refusal(401, "unauthorized",
                   "the WebSocket needs 'Authorization: Bearer <token>' or "
                   "'?access_token=<token>'");
  return std::nullopt;
}

std::optional<Response> answerReadFailure(beast::error_code ec, std::size_t body_limit_bytes) {
  // Gone, or too slow (the header or read deadline: a slowloris client is simply dropped).
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::operation_aborted || ec == net::error::connection_reset ||
      ec == net::error::eof)
    return std::nullopt;
  if (ec == http::error::body_limit)
    return refusal(413, "payload_too_large",
                   "request body over " + std::to_string(body_limit_bytes) + " bytes");
  if (ec == http::error::header_limit)
    return refusal(431, "headers_too_large", "request headers too large");
  return refusal(400, "bad_request", "malformed HTTP request: " + ec.message());
}

http::response<http::string_body> httpResponse(const Response& response, bool keep_alive) {
  http::response<http::string_body> res(static_cast<http::status>(response.status), 11);
  res.set(http::field::server, "actpermoma");
  res.set(http::field::content_type, response.content_type);
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(keep_alive);
  res.body() = response.body;
  res.prepare_payload();
  return res;
}

Response refusal(int status, const std::string& code, const std::string& message) {
  return {status, "application/json", errorBody(code, message)};
}

Response refusal(const ApiError& e) { return refusal(e.status(), e.code(), e.what()); }

Response internalError() {
  return {500, "application/json",
          R"({"error":{"code":"internal","message":"internal error while handling the request"}})"};
}

}  // namespace apm::server
