#include "apm/server/http_server.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/static_files.hpp"
#include "ws_session.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

constexpr std::uint32_t kHeaderLimitBytes = 16 * 1024;

Response refuse(int status, const std::string& code, const std::string& message) {
  return {status, "application/json", errorBody(code, message)};
}

// The request line's target split into a decoded path and its query.
Request toRequest(const http::request<http::string_body>& req) {
  Request r;
  r.method = std::string(req.method_string());
  const std::string target(req.target());
  const auto q = target.find('?');
  r.path = percentDecode(target.substr(0, q), false);
  if (q != std::string::npos) r.query = parseQuery(target.substr(q + 1));
  r.body = req.body();
  if (const auto it = req.find(http::field::authorization); it != req.end())
    r.authorization = std::string(it->value());
  return r;
}

bool isApi(const std::string& path) { return path == "/api" || path.rfind("/api/", 0) == 0; }

constexpr const char* kWebSocketPath = "/ws";

// The bearer header, or the access_token query parameter (a browser cannot set headers on a
// WebSocket). Throws ApiError 400 for a malformed query.
bool upgradeAuthorised(const http::request<http::string_body>& req, const std::string& token) {
  if (token.empty()) return true;
  if (const auto it = req.find(http::field::authorization);
      it != req.end() && it->value() == "Bearer " + token)
    return true;
  const std::string target(req.target());
  const auto q = target.find('?');
  if (q == std::string::npos) return false;
  const auto query = parseQuery(target.substr(q + 1));
  const auto it = query.find("access_token");
  return it != query.end() && it->second == token;
}

}  // namespace

struct HttpServer::Impl {
  // Declared before the io_context: sessions still queued in it count down as it is destroyed.
  std::atomic<int> sessions{0};
  ServerConfig config;
  std::shared_ptr<const Router> router;
  std::shared_ptr<WsHub> hub;  // null: no /ws
  std::atomic<bool> closing{false};  // stop() has begun: no new sessions
  std::mutex ws_mutex;
  std::vector<std::weak_ptr<WsSession>> ws_sessions;
  net::io_context ioc;
  std::optional<tcp::acceptor> acceptor;
  std::vector<std::thread> threads;
  std::uint16_t port = 0;
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool started = false;
  bool stopping = false;
  bool finished = false;

  Response handle(const http::request<http::string_body>& raw) const;
  void accept();
  void track(const std::shared_ptr<WsSession>& session);
  std::vector<std::shared_ptr<WsSession>> liveWebSockets();
  void closeWebSockets();
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, HttpServer::Impl& server, bool over_capacity)
      : stream_(std::move(socket)), server_(server), slot_(server.sessions),
        over_capacity_(over_capacity) {}

  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->body_limit(server_.config.body_limit_bytes);
    parser_->header_limit(kHeaderLimitBytes);
    stream_.expires_after(std::chrono::seconds(server_.config.read_timeout_s));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       self->onRead(ec);
                     });
  }

  void onRead(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted || ec == net::error::connection_reset)
      return close();
    if (ec == http::error::body_limit)
      return write(refuse(413, "payload_too_large",
                          "request body over " + std::to_string(server_.config.body_limit_bytes) +
                              " bytes"),
                   false);
    if (ec == http::error::header_limit)
      return write(refuse(431, "headers_too_large", "request headers too large"), false);
    if (ec) return write(refuse(400, "bad_request", "malformed HTTP request: " + ec.message()), false);
    const auto& req = parser_->get();
    if (over_capacity_)
      return write(refuse(503, "too_many_sessions",
                          "the server has " + std::to_string(server_.config.max_sessions) +
                              " open connections; try again"),
                   false);
    if (beast::websocket::is_upgrade(req)) return upgrade();
    write(server_.handle(req), req.keep_alive());
  }

  // Hands the connection to a WebSocket session, or refuses it with a JSON error.
  void upgrade() {
    const auto& req = parser_->get();
    const std::string target(req.target());
    const std::string path = target.substr(0, target.find('?'));
    if (path != kWebSocketPath || !server_.hub)
      return write(refuse(404, "not_found", "no WebSocket endpoint at " + path), false);
    if (server_.closing)
      return write(refuse(503, "shutting_down", "the server is shutting down"), false);
    bool authorised = false;
    try {
      authorised = upgradeAuthorised(req, server_.config.token);
    } catch (const ApiError& e) {
      return write(refuse(e.status(), e.code(), e.what()), false);
    }
    if (!authorised)
      return write(refuse(401, "unauthorized",
                          "the WebSocket needs 'Authorization: Bearer <token>' or "
                          "'?access_token=<token>'"),
                   false);
    auto session =
        std::make_shared<WsSession>(stream_.release_socket(), server_.hub, std::move(slot_));
    server_.track(session);
    session->run(parser_->release());
  }

  void write(const Response& response, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(response.status), 11);
    res->set(http::field::server, "actpermoma");
    res->set(http::field::content_type, response.content_type);
    res->set(http::field::cache_control, "no-store");
    res->body() = response.body;
    res->keep_alive(keep_alive);
    res->prepare_payload();
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
                        if (ec || !keep_alive) return self->close();
                        self->read();
                      });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  HttpServer::Impl& server_;
  SessionSlot slot_;  // handed to the WebSocket on an upgrade
  bool over_capacity_;
};

}  // namespace

Response HttpServer::Impl::handle(const http::request<http::string_body>& raw) const {
  Request request;
  try {
    request = toRequest(raw);
  } catch (const ApiError& e) {
    return refuse(e.status(), e.code(), e.what());
  }
  if (isApi(request.path)) return router->dispatch(std::move(request), config.token);
  if (hub && request.path == kWebSocketPath)
    return refuse(426, "upgrade_required", "/ws is a WebSocket endpoint: send an Upgrade request");
  if (request.method != "GET" && request.method != "HEAD")
    return refuse(405, "method_not_allowed", request.method + " is not allowed on static files");
  if (config.web_dir.empty()) {
    if (request.path == "/" || request.path == "/index.html") return builtinIndexPage();
    return refuse(404, "not_found", "no file " + request.path);
  }
  return serveStatic(config.web_dir, request.path);
}

void HttpServer::Impl::accept() {
  acceptor->async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor->is_open()) return;
    if (!ec && !closing) {
      const bool over = sessions.load() >= config.max_sessions;
      std::make_shared<Session>(std::move(socket), *this, over)->run();
    }
    accept();
  });
}

void HttpServer::Impl::track(const std::shared_ptr<WsSession>& session) {
  std::lock_guard lock(ws_mutex);
  std::erase_if(ws_sessions, [](const std::weak_ptr<WsSession>& w) { return w.expired(); });
  ws_sessions.push_back(session);
}

std::vector<std::shared_ptr<WsSession>> HttpServer::Impl::liveWebSockets() {
  std::lock_guard lock(ws_mutex);
  std::vector<std::shared_ptr<WsSession>> live;
  for (const auto& w : ws_sessions)
    if (auto s = w.lock()) live.push_back(std::move(s));
  return live;
}

// Sends every WebSocket its close frame and waits (at most the grace) for the handshakes; a
// client that stopped reading does not get to hold the shutdown up.
void HttpServer::Impl::closeWebSockets() {
  if (!hub) return;
  for (const auto& s : liveWebSockets()) s->shutdown();
  bool on_io_thread = false;  // then waiting would only hold up the closes themselves
  for (const std::thread& t : threads) on_io_thread |= t.get_id() == std::this_thread::get_id();
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(hub->config().close_grace_ms);
  while (!on_io_thread && std::chrono::steady_clock::now() < deadline && !liveWebSockets().empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

HttpServer::HttpServer(ServerConfig config, std::shared_ptr<const Router> router,
                       std::shared_ptr<WsHub> hub)
    : impl_(std::make_unique<Impl>()) {
  if (const auto err = config.validate(); !err.empty())
    throw std::invalid_argument("server config: " + err);
  if (!router) throw std::invalid_argument("HttpServer: no router");
  impl_->config = std::move(config);
  impl_->router = std::move(router);
  impl_->hub = std::move(hub);
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::start() {
  Impl& s = *impl_;
  {
    std::lock_guard lock(s.mutex);
    if (s.started) throw std::logic_error("HttpServer::start: already started");
  }
  beast::error_code ec;
  const auto address = net::ip::make_address(s.config.host, ec);
  if (ec) throw std::runtime_error("cannot listen on '" + s.config.host + "': not an IP address");
  const tcp::endpoint endpoint(address, static_cast<std::uint16_t>(s.config.port));
  s.acceptor.emplace(s.ioc);
  s.acceptor->open(endpoint.protocol(), ec);
  if (!ec) s.acceptor->set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor->bind(endpoint, ec);
  if (!ec) s.acceptor->listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + s.config.host + ":" +
                             std::to_string(s.config.port) + ": " + ec.message());
  s.port = s.acceptor->local_endpoint().port();
  s.accept();
  for (int i = 0; i < s.config.threads; ++i) s.threads.emplace_back([&s] { s.ioc.run(); });
  std::lock_guard lock(s.mutex);
  s.started = true;
}

std::uint16_t HttpServer::port() const { return impl_->port; }
int HttpServer::openSessions() const { return impl_->sessions.load(); }

void HttpServer::stop() {
  Impl& s = *impl_;
  {
    std::lock_guard lock(s.mutex);
    if (!s.started || s.stopping) return;
    s.stopping = true;
  }
  s.closing = true;
  s.closeWebSockets();
  s.ioc.stop();
  for (std::thread& t : s.threads)
    if (t.joinable() && t.get_id() != std::this_thread::get_id()) t.join();
  // Sessions left (their clients did not answer the close) stay queued in the stopped
  // io_context: take them out of the hub, so no episode worker posts to it any more.
  if (s.hub)
    for (const auto& session : s.liveWebSockets()) s.hub->detach(*session);
  // The I/O threads are gone: nothing else touches the acceptor. Closing it frees the port even
  // while this object lives on.
  beast::error_code ignored;
  if (s.acceptor) s.acceptor->close(ignored);
  {
    std::lock_guard lock(s.mutex);
    s.finished = true;
  }
  s.finished_cv.notify_all();
}

void HttpServer::wait() {
  std::unique_lock lock(impl_->mutex);
  impl_->finished_cv.wait(lock, [this] { return impl_->finished || !impl_->started; });
}

}  // namespace apm::server
