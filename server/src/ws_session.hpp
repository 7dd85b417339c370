#pragma once
// One WebSocket connection, upgraded from an HTTP session on /ws: it reads the client's
// subscribe / unsubscribe / ping messages and answers them, and writes what the hub queues
// for it, one write in flight, from its bounded send queue. A client that takes nothing while
// its queue overflows for the hub's stall_timeout_ms is disconnected (it holds a slot and a
// full queue, and reads nothing anyway). Everything on the socket happens on the connection's
// strand; deliver() may be called from any thread. Each text message is handled by
// handleClientMessage (ws_client_message.hpp); a throw while handling one is answered as an error
// message.
#include <memory>
#include <string>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "apm/server/ws_hub.hpp"
#include "apm/server/ws_send_queue.hpp"
#include "connection_slots.hpp"

namespace apm::server {

class WsSession final : public WsSubscriber, public std::enable_shared_from_this<WsSession> {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;

  // `slot` counts this session while it lives (the server's WebSocket caps).
  WsSession(Socket socket, std::shared_ptr<WsHub> hub, ConnectionSlots::Slot slot);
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
  void replyError(const std::string& message);
  void writeNext();
  void watchStall(std::uint64_t taken);
  void end();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::asio::any_io_executor strand_;  // copied once: shutdown() posts from other threads
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<WsHub> hub_;
  ConnectionSlots::Slot slot_;
  WsSendQueue queue_;
  boost::asio::steady_timer stall_timer_;
  bool accepted_ = false;  // on the strand
  bool ended_ = false;     // on the strand: closing or closed, nothing more is written
};

}  // namespace apm::server
