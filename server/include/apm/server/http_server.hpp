#pragma once
// The HTTP side of the planning server (Boost.Beast, after its advanced server): one session per
// connection reading a request, answering it, and reading the next (one write in flight), with a
// body limit (413), a read timeout, and a cap on sessions (503 past it). Requests under /api go to
// the router; everything else is a static file from the web folder (or the built-in index page).
// With a WebSocket hub, an Upgrade request on /ws becomes a WebSocket session (counted in the
// session cap; with a token it needs "Authorization: Bearer <token>" or "?access_token=<token>",
// since browsers cannot set headers on a WebSocket); without one, /ws is 404.
// start() binds and runs the I/O threads; stop() sends every WebSocket a close frame ("going
// away"), closes the listener and every session, waits for the threads, and may be called from
// a signal handler's thread.
#include <cstdint>
#include <memory>

#include "apm/server/router.hpp"
#include "apm/server/server_config.hpp"
#include "apm/server/ws_hub.hpp"

namespace apm::server {

class HttpServer {
 public:
  struct Impl;  // public so the sessions (in the .cpp) can name it
  // Throws std::invalid_argument for an invalid config.
  HttpServer(ServerConfig config, std::shared_ptr<const Router> router,
             std::shared_ptr<WsHub> hub = nullptr);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds host:port and starts the I/O threads. Throws std::runtime_error if it cannot bind,
  // std::logic_error when called a second time (a stopped server is not restarted).
  void start();
  // The bound port (the chosen one when the config asked for 0).
  [[nodiscard]] std::uint16_t port() const;
  // Closes the WebSockets (waiting at most the hub's close_grace_ms for their handshakes), stops
  // the I/O threads, drops every session and closes the listener (the port is free once it
  // returns). Idempotent.
  void stop();
  // Blocks until stop() has finished.
  void wait();
  [[nodiscard]] int openSessions() const;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace apm::server
