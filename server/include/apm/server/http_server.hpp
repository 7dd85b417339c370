#pragma once
// The HTTP side of the planning server (Boost.Beast, after its advanced server): one session per
// connection (http_session.hpp) reading a request, answering it, and reading the next. What one
// client can cost is bounded by ServerConfig: a header deadline and a read deadline, a body limit
// (413), and separate caps on HTTP connections (503; at the cap one that has waited over a second
// for its headers is dropped to make room) and WebSockets (503 on the upgrade, in all and per
// Origin). Every request must name this server in its Host and, when it changes state, come from
// its own Origin or a trusted one (site_policy.hpp). Requests under /api go to the router;
// everything else is a static file from the web folder (or the built-in index page). With a
// WebSocket hub, an Upgrade request on /ws becomes a WebSocket session (with a token it needs
// "Authorization: Bearer <token>" or "?access_token=<token>", since browsers cannot set headers
// on a WebSocket); without one, /ws is 404. Nothing a request sends or makes a handler throw
// ends the process: it becomes that request's JSON answer.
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
  [[nodiscard]] int openHttpConnections() const;
  [[nodiscard]] int openWebSockets() const;
  [[nodiscard]] int openSessions() const;  // both

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace apm::server
