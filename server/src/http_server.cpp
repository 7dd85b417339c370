#include "apm/server/http_server.hpp"

#include <atomic>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>

#include "apm/server/site_policy.hpp"
#include "connection_slots.hpp"
#include "header_watch.hpp"
#include "http_session.hpp"
#include "ws_session.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// At the connection cap, a connection that has waited this long for a request's headers is
// dropped for a new one (header_watch.hpp): real clients send theirs at once.
constexpr auto kSlowHeaderGrace = std::chrono::seconds(1);

ConnectionCaps capsOf(const ServerConfig& c) {
  return {c.max_http_connections, c.max_websockets, c.max_websockets_per_origin};
}

}  // namespace

struct HttpServer::Impl {
  Impl(ServerConfig c, std::shared_ptr<const Router> r, std::shared_ptr<WsHub> h)
      : config(std::move(c)), router(std::move(r)), hub(std::move(h)), slots(capsOf(config)) {}
  // The watch outlives the io_context (sessions destroyed with it end their tickets), but the
  // drops it holds carry the context's executors: they go first.
  ~Impl() { watch.clear(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ServerConfig config;
  std::shared_ptr<const Router> router;
  std::shared_ptr<WsHub> hub;  // null: no /ws
  // Declared before the io_context: sessions still queued in it give their slots back (and
  // read the context) as it is destroyed.
  ConnectionSlots slots;
  HeaderWatch watch;
  std::optional<SitePolicy> site;        // once the port is bound
  std::optional<HttpContext> context;    // the same
  std::atomic<bool> closing{false};      // stop() has begun: no new sessions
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

  void accept();
  void runIo();
  void track(const std::shared_ptr<WsSession>& session);
  std::vector<std::shared_ptr<WsSession>> liveWebSockets();
  void closeWebSockets();
};

void HttpServer::Impl::accept() {
  acceptor->async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor->is_open()) return;
    if (!ec && !closing) {
      // Accepting is one chain of handlers: no other thread takes a slot meanwhile.
      const bool make_room =
          slots.httpOpen() >= slots.caps().http && watch.dropOldest(kSlowHeaderGrace);
      auto slot = slots.http(/*past_cap=*/make_room);
      std::make_shared<HttpSession>(std::move(socket), *context, std::move(slot))->run();
    }
    accept();
  });
}

// Every session answers what its handlers throw; should anything still escape one, it must not
// end the thread (and with it the process): it is said and the thread serves on.
void HttpServer::Impl::runIo() {
  for (;;) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "actpermoma-server: an I/O handler threw (" << e.what() << "); serving on"
                << std::endl;
    } catch (...) {
      std::cerr << "actpermoma-server: an I/O handler threw; serving on" << std::endl;
    }
  }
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
                       std::shared_ptr<WsHub> hub) {
  if (const auto err = config.validate(); !err.empty())
    throw std::invalid_argument("server config: " + err);
  if (!router) throw std::invalid_argument("HttpServer: no router");
  impl_ = std::make_unique<Impl>(std::move(config), std::move(router), std::move(hub));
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
  s.site.emplace(s.config, s.port);
  s.context.emplace(HttpContext{s.config, *s.router, s.hub, s.slots, s.watch, *s.site, s.closing,
                                [&s](const std::shared_ptr<WsSession>& ws) { s.track(ws); }});
  s.accept();
  for (int i = 0; i < s.config.threads; ++i) s.threads.emplace_back([&s] { s.runIo(); });
  std::lock_guard lock(s.mutex);
  s.started = true;
}

std::uint16_t HttpServer::port() const { return impl_->port; }
int HttpServer::openHttpConnections() const { return impl_->slots.httpOpen(); }
int HttpServer::openWebSockets() const { return impl_->slots.webSocketsOpen(); }
int HttpServer::openSessions() const { return openHttpConnections() + openWebSockets(); }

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
