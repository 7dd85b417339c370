#include "http_session.hpp"

#include <cctype>
#include <iterator>
#include <vector>

#include <boost/beast/websocket.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/bearer_token.hpp"
#include "apm/server/static_files.hpp"
#include "apm/server/utf8.hpp"
#include "ws_session.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

constexpr std::uint32_t kHeaderLimitBytes = 16 * 1024;
constexpr const char* kWebSocketPath = "/ws";
// After a final answer: how long, and how much, of what the client still sends is read and
// dropped before the socket closes (closing with unread data would reset the connection, and
// the client might lose the answer).
constexpr auto kLinger = std::chrono::seconds(2);
constexpr std::size_t kMaxDrainBytes = 1 << 20;

Response refusal(int status, const std::string& code, const std::string& message) {
  return {status, "application/json", errorBody(code, message)};
}

Response refusal(const ApiError& e) { return refusal(e.status(), e.code(), e.what()); }

// Written without building JSON: nothing here can throw while another throw is being answered.
Response internalError() {
  return {500, "application/json",
          R"({"error":{"code":"internal","message":"internal error while handling the request"}})"};
}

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

// The API's router, or a static file from the web folder (the built-in page without one).
Response answer(const HttpContext& c, const http::request<http::string_body>& raw,
                const RequestTarget& target) {
  Request r;
  r.method = std::string(raw.method_string());
  r.path = target.path;
  r.query = target.query;
  r.body = raw.body();
  if (const auto it = raw.find(http::field::authorization); it != raw.end())
    r.authorization = std::string(it->value());
  if (isApi(r.path)) return c.router.dispatch(std::move(r), c.config.token);
  if (c.hub && r.path == kWebSocketPath)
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

HttpSession::HttpSession(Socket socket, const HttpContext& context,
                         std::optional<ConnectionSlots::Slot> slot)
    : stream_(std::move(socket)), context_(context), slot_(std::move(slot)) {}

void HttpSession::run() {
  net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
    if (self->slot_) return self->readHeader();
    self->finish(refusal(503, "too_many_connections",
                         "the server has " + std::to_string(self->context_.slots.caps().http) +
                             " connections open; try again"));
  });
}

void HttpSession::readHeader() {
  parser_.emplace();
  parser_->body_limit(context_.config.body_limit_bytes);
  parser_->header_limit(kHeaderLimitBytes);
  request_start_ = Clock::now();
  reading_header_ = true;
  head_ = false;
  ticket_ = context_.watch.begin(
      [weak = weak_from_this(), executor = stream_.get_executor(), round = ++header_round_] {
        net::post(executor, [weak, round] {
          if (auto self = weak.lock()) self->dropIfSlow(round);
        });
      });
  stream_.expires_after(std::chrono::seconds(context_.config.header_timeout_s));
  http::async_read_header(stream_, buffer_, *parser_,
                          [self = shared_from_this()](beast::error_code ec, std::size_t) {
                            self->onHeader(ec);
                          });
}

// Still waiting for the same request's headers (not a later request's): its read ends with
// operation_aborted.
void HttpSession::dropIfSlow(std::uint64_t round) {
  if (reading_header_ && round == header_round_) closeNow();
}

void HttpSession::onHeader(beast::error_code ec) {
  reading_header_ = false;
  if (ticket_) context_.watch.end(*ticket_);
  ticket_.reset();
  if (ec) return readFailed(ec);
  try {
    checkHead();
    if (beast::websocket::is_upgrade(parser_->get())) return upgrade();
    readBody();
  } catch (const ApiError& e) {
    finish(refusal(e));
  } catch (const std::exception&) {
    finish(internalError());
  }
}

// Refuses (ApiError) before any body is read: a foreign Host or Origin, a target no route or
// file can mean, a body that is not JSON.
void HttpSession::checkHead() {
  const auto& req = parser_->get();
  head_ = req.method() == http::verb::head;
  std::vector<std::string_view> hosts;
  for (auto [it, end] = req.equal_range(http::field::host); it != end; ++it) hosts.push_back(sv(it->value()));
  const std::string host = context_.site.checkHost(hosts);
  target_ = parseRequestTarget(sv(req.target()));
  context_.site.checkOrigin(sv(req.method_string()), beast::websocket::is_upgrade(req),
                            singleHeader(req, http::field::origin, "Origin"), host);
  const bool has_body = req.chunked() || parser_->content_length().value_or(0) > 0;
  if (has_body && isApi(target_.path)) {
    const auto type = singleHeader(req, http::field::content_type, "Content-Type");
    if (!type || !isJson(*type))
      throw ApiError(415, "unsupported_media_type",
                     "a request body must be JSON, sent with 'Content-Type: application/json'");
  }
}

void HttpSession::readBody() {
  if (parser_->is_done()) return onBody({});
  stream_.expires_at(request_start_ + std::chrono::seconds(context_.config.read_timeout_s));
  http::async_read(stream_, buffer_, *parser_,
                   [self = shared_from_this()](beast::error_code ec, std::size_t) {
                     self->onBody(ec);
                   });
}

void HttpSession::onBody(beast::error_code ec) {
  if (ec) return readFailed(ec);
  const bool keep_alive = parser_->get().keep_alive();
  Response response;
  try {
    response = answer(context_, parser_->get(), target_);
  } catch (...) {  // the router answers its handlers' throws; this is for everything else
    response = internalError();
  }
  write(response, keep_alive);
}

// Hands the connection to a WebSocket session, or refuses it with a JSON error.
void HttpSession::upgrade() {
  const auto& req = parser_->get();
  if (target_.path != kWebSocketPath || !context_.hub)
    return finish(refusal(404, "not_found", "no WebSocket endpoint at " + echoText(target_.path)));
  if (context_.closing) return finish(refusal(503, "shutting_down", "the server is shutting down"));
  const std::string& token = context_.config.token;
  const auto auth = req.find(http::field::authorization);
  if (!token.empty() &&
      !tokenPresented(token, auth == req.end() ? std::string_view() : sv(auth->value()), target_.query,
                      /*query_allowed=*/true))
    return finish(refusal(401, "unauthorized",
                          "the WebSocket needs 'Authorization: Bearer <token>' or "
                          "'?access_token=<token>'"));
  const auto origin = req.find(http::field::origin);
  std::string why;
  auto ws_slot = context_.slots.webSocket(
      origin == req.end() ? std::string() : echoText(sv(origin->value()), 64), &why);
  if (!ws_slot) return finish(refusal(503, "too_many_websockets", why + "; try again later"));
  auto session =
      std::make_shared<WsSession>(stream_.release_socket(), context_.hub, std::move(*ws_slot));
  context_.track(session);
  session->run(parser_->release());
}

void HttpSession::readFailed(beast::error_code ec) {
  // Gone, or too slow (the header or read deadline: a slowloris client is simply dropped).
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::operation_aborted || ec == net::error::connection_reset ||
      ec == net::error::eof)
    return closeNow();
  if (ec == http::error::body_limit)
    return finish(refusal(413, "payload_too_large",
                          "request body over " + std::to_string(context_.config.body_limit_bytes) +
                              " bytes"));
  if (ec == http::error::header_limit)
    return finish(refusal(431, "headers_too_large", "request headers too large"));
  finish(refusal(400, "bad_request", "malformed HTTP request: " + ec.message()));
}

void HttpSession::write(const Response& response, bool keep_alive) {
  const auto status = static_cast<http::status>(response.status);
  const auto headers = [&](auto& res) {
    res.set(http::field::server, "actpermoma");
    res.set(http::field::content_type, response.content_type);
    res.set(http::field::cache_control, "no-store");
    res.keep_alive(keep_alive);
  };
  if (head_) {  // the headers a GET would get, no body
    auto res = std::make_shared<http::response<http::empty_body>>(status, 11);
    headers(*res);
    res->content_length(response.body.size());
    return send(std::move(res), keep_alive);
  }
  auto res = std::make_shared<http::response<http::string_body>>(status, 11);
  headers(*res);
  res->body() = response.body;
  res->prepare_payload();
  send(std::move(res), keep_alive);
}

template <class Message>
void HttpSession::send(std::shared_ptr<Message> message, bool keep_alive) {
  // The client must take the answer within the read timeout (a handler may have taken long).
  stream_.expires_after(std::chrono::seconds(context_.config.read_timeout_s));
  http::async_write(stream_, *message,
                    [self = shared_from_this(), message, keep_alive](beast::error_code ec, std::size_t) {
                      if (ec) return self->closeNow();
                      if (!keep_alive) return self->lingerThenClose();
                      self->readHeader();
                    });
}

void HttpSession::finish(const Response& response) { write(response, false); }

void HttpSession::lingerThenClose() {
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  stream_.expires_after(kLinger);
  drain();
}

void HttpSession::drain() {
  stream_.async_read_some(net::buffer(drain_buffer_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                            self->drained_bytes_ += n;
                            if (ec || self->drained_bytes_ > kMaxDrainBytes) return self->closeNow();
                            self->drain();
                          });
}

void HttpSession::closeNow() {
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.socket().close(ignored);
}

}  // namespace apm::server
