#pragma once
// One HTTP connection (after Beast's advanced server): it reads a request's headers within the
// header deadline, checks them before reading any body (Host, target, Origin, Content-Type:
// http_answer.hpp, which also answers), reads the body within the read deadline, answers, and
// reads the next (one write in flight). A WebSocket upgrade on /ws becomes a WsSession. Every
// refusal, and anything thrown while a request is handled, is that request's JSON answer; a
// connection that gets a final answer is shut down gracefully (what the client still sends is
// read and dropped for a moment, so it sees the answer rather than a reset).
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "apm/server/request_target.hpp"
#include "apm/server/router.hpp"
#include "apm/server/server_config.hpp"
#include "apm/server/site_policy.hpp"
#include "apm/server/ws_hub.hpp"
#include "connection_slots.hpp"
#include "header_watch.hpp"

namespace apm::server {

class WsSession;

// What every session of one server shares; it outlives them all.
struct HttpContext {
  const ServerConfig& config;
  const Router& router;
  std::shared_ptr<WsHub> hub;  // null: no /ws
  ConnectionSlots& slots;
  HeaderWatch& watch;
  const SitePolicy& site;
  const std::atomic<bool>& closing;  // stop() has begun: no new WebSockets
  std::function<void(const std::shared_ptr<WsSession>&)> track;  // a new WebSocket, for stop()
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  // Without a slot the server is at its connection cap: the answer is 503 at once.
  HttpSession(Socket socket, const HttpContext& context,
              std::optional<ConnectionSlots::Slot> slot);
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  using Parser = boost::beast::http::request_parser<boost::beast::http::string_body>;

  void readHeader();
  void onHeader(boost::beast::error_code ec);
  void readBody();
  void onBody(boost::beast::error_code ec);
  void upgrade();
  void readFailed(boost::beast::error_code ec);
  void write(const Response& response, bool keep_alive);
  template <class Message>
  void send(std::shared_ptr<Message> message, bool keep_alive);
  void finish(const Response& response);  // answers, then shuts the connection down
  void lingerThenClose();
  void drain();
  void dropIfSlow(std::uint64_t round);
  void closeNow();

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::optional<Parser> parser_;
  const HttpContext& context_;
  std::optional<ConnectionSlots::Slot> slot_;
  std::optional<HeaderWatch::Ticket> ticket_;
  bool reading_header_ = false;
  std::uint64_t header_round_ = 0;  // which request's headers are awaited
  Clock::time_point request_start_;
  RequestTarget target_;
  bool head_ = false;  // answer with the headers only
  std::array<char, 4096> drain_buffer_{};
  std::size_t drained_bytes_ = 0;
};

}  // namespace apm::server
