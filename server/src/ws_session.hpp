#pragma once
// One WebSocket connection, upgraded from an HTTP session on /ws: it reads the client's
// subscribe / unsubscribe / ping messages and answers them, and writes what the hub queues
// for it, one write in flight, from its bounded send queue. Everything on the socket happens on
// the connection's strand; deliver() may be called from any thread.
#include <atomic>
#include <memory>
#include <string>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "apm/server/ws_hub.hpp"
#include "apm/server/ws_send_queue.hpp"

namespace apm::server {

// One open connection in the server's session count while it lives; an HTTP session hands its
// slot to the WebSocket it becomes, so the upgrade is never counted twice.
class SessionSlot {
 public:
  explicit SessionSlot(std::atomic<int>& count) : count_(&count) { ++*count_; }
  SessionSlot(SessionSlot&& other) noexcept : count_(std::exchange(other.count_, nullptr)) {}
  SessionSlot(const SessionSlot&) = delete;
  SessionSlot& operator=(const SessionSlot&) = delete;
  SessionSlot& operator=(SessionSlot&&) = delete;
  ~SessionSlot() {
    if (count_) --*count_;
  }

 private:
  std::atomic<int>* count_;
};

class WsSession final : public WsSubscriber, public std::enable_shared_from_this<WsSession> {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;

  // `slot` counts this session while it lives (the server's session cap).
  WsSession(Socket socket, std::shared_ptr<WsHub> hub, SessionSlot slot);
  ~WsSession() override;
  WsSession(const WsSession&) = delete;
  WsSession& operator=(const WsSession&) = delete;

  // Answers the upgrade request, then reads client messages until the connection ends.
  void run(UpgradeRequest upgrade);
  // Any thread: leaves the hub and sends a close frame ("going away").
  void shutdown();

  void deliver(const WsMessage& message) noexcept override;
  [[nodiscard]] WsQueueStats queueStats() const override { return queue_.stats(); }

 private:
  void onAccept(boost::beast::error_code ec);
  void read();
  void onRead(boost::beast::error_code ec);
  void handleText(const std::string& text);
  void reply(std::string text);
  void replyError(const std::string& message, const std::string& field = {});
  void writeNext();
  void end();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::asio::any_io_executor strand_;  // copied once: shutdown() posts from other threads
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<WsHub> hub_;
  SessionSlot slot_;
  WsSendQueue queue_;
  bool accepted_ = false;  // on the strand
  bool ended_ = false;     // on the strand: closing or closed, nothing more is written
};

}  // namespace apm::server
