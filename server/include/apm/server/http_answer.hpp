#pragma once
// What the server answers to one HTTP request, apart from the socket: the parser's limits, the
// checks on a request's head before its body is read (Host, target, Origin, Content-Type), the
// answer to a whole request (the API's router, a static file, the built-in page, the errors), the
// refusals of a WebSocket upgrade, and the answers to a failed read. The HTTP session reads and
// writes around these; the HTTP fuzz target calls the same ones on bytes. None of them throws
// past a refusal: everything a client can cause is a JSON error answer.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/beast/core/error.hpp>
#include <boost/beast/http.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/request_target.hpp"
#include "apm/server/router.hpp"
#include "apm/server/server_config.hpp"
#include "apm/server/site_policy.hpp"

namespace apm::server {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;
using HttpRequestParser = boost::beast::http::request_parser<boost::beast::http::string_body>;

inline constexpr const char* kWebSocketPath = "/ws";

// What every request of one server is answered from; it outlives them all.
struct HttpAnswerContext {
  const ServerConfig& config;  // the token, the web folder, the body limit
  const Router& router;
  const SitePolicy& site;
  bool serves_web_socket = false;  // a hub listens on /ws
};

// The body and header limits every request is read with.
void limitRequestParser(HttpRequestParser& parser, std::size_t body_limit_bytes);

// The refusal of a request whose head (read, body not yet) the site policy, its target or its
// Content-Type refuses; nullopt otherwise, with its target in `target`.
[[nodiscard]] std::optional<Response> refuseRequestHead(const HttpAnswerContext& c,
                                                        const HttpRequestParser& parser,
                                                        RequestTarget& target);

// The answer to a whole request whose head passed refuseRequestHead.
[[nodiscard]] Response answerRequest(const HttpAnswerContext& c, const HttpRequest& request,
                                     const RequestTarget& target) noexcept;

// Why an upgrade whose head passed is refused before a WebSocket slot is sought: no WebSocket
// there, the server closing, no token; nullopt: it may have a slot.
[[nodiscard]] std::optional<Response> refuseUpgrade(const HttpAnswerContext& c,
                                                    const HttpRequest& request,
                                                    const RequestTarget& target, bool closing);

// The answer to a read that failed; nullopt: the client is gone or too slow, and the connection
// is dropped without one.
[[nodiscard]] std::optional<Response> answerReadFailure(boost::beast::error_code ec,
                                                        std::size_t body_limit_bytes);

// The message sent for `response` (its headers: Server, Content-Type, Cache-Control, keep-alive,
// Content-Length).
[[nodiscard]] boost::beast::http::response<boost::beast::http::string_body> httpResponse(
    const Response& response, bool keep_alive);

[[nodiscard]] Response refusal(int status, const std::string& code, const std::string& message);
[[nodiscard]] Response refusal(const ApiError& e);
// Written without building JSON: nothing here can throw while another throw is being answered.
[[nodiscard]] Response internalError();

}  // namespace apm::server
