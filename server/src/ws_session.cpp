#include "ws_session.hpp"

#include "apm/server/ws_client_message.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;

}  // namespace

WsSession::WsSession(Socket socket, std::shared_ptr<WsHub> hub, ConnectionSlots::Slot slot)
    : ws_(std::move(socket)),
      strand_(ws_.get_executor()),
      hub_(std::move(hub)),
      slot_(std::move(slot)),
      queue_(hub_->config().queue),
      stall_timer_(strand_) {
  // Small messages (replies, status) must not wait for the client's delayed ACK.
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().set_option(net::ip::tcp::no_delay(true), ignored);
}

WsSession::~WsSession() { hub_->detach(*this); }

void WsSession::run(UpgradeRequest upgrade) {
  net::dispatch(strand_, [self = shared_from_this(), req = std::move(upgrade)] {
    auto& ws = self->ws_;
    // The websocket stream keeps its own timeouts: handshake 30 s, then pings when idle and
    // a close after 300 s without a word from the client.
    beast::get_lowest_layer(ws).expires_never();
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "actpermoma"); }));
    ws.read_message_max(self->hub_->config().max_incoming_message_bytes);
    // One frame per message, one gather write: Beast would otherwise cut a 50 KB snapshot into
    // 4 KB frames, a write each.
    ws.auto_fragment(false);
    ws.async_accept(req, [self](beast::error_code ec) { self->onAccept(ec); });
  });
}

void WsSession::onAccept(beast::error_code ec) {
  if (ec || ended_) return end();
  accepted_ = true;
  hub_->attach(*this);
  read();
}

void WsSession::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->onRead(ec);
  });
}

void WsSession::onRead(beast::error_code ec) {
  // Closed by the client, timed out, or a message over the size cap (Beast closes with 1009).
  if (ec) return end();
  try {
    if (ws_.got_text())
      handleClientMessage(*hub_, *this, beast::buffers_to_string(buffer_.data()));
    else
      replyError("binary messages are not accepted; send JSON text");
  } catch (const std::exception&) {
    replyError("internal error while handling the message");
  }
  buffer_.consume(buffer_.size());
  read();
}

void WsSession::replyError(const std::string& message) {
  replyTo(*this, clientErrorMessage(message));
}

void WsSession::deliver(const WsMessage& message) noexcept {
  try {
    const bool start_writer = queue_.push(message);  // else the writer will get to it
    const auto overflow = queue_.overflowAlarm();
    if (!start_writer && !overflow) return;
    // Expired while this session is being destroyed: nothing is written any more.
    auto self = weak_from_this().lock();
    if (!self) return;
    if (start_writer) net::post(strand_, [self] { self->writeNext(); });
    if (overflow) net::post(strand_, [self, taken = *overflow] { self->watchStall(taken); });
  } catch (const std::exception&) {
    // Out of memory: this client misses the message.
  }
}

// The queue began to overflow with `taken` messages taken so far: if the client has taken none
// more when the timeout ends, it is not reading, and goes (no close frame could reach it).
void WsSession::watchStall(std::uint64_t taken) {
  if (ended_) return;
  stall_timer_.expires_after(std::chrono::milliseconds(hub_->config().stall_timeout_ms));
  stall_timer_.async_wait([self = shared_from_this(), taken](beast::error_code ec) {
    if (ec || self->ended_ || self->queue_.taken() != taken) return;
    self->hub_->countStalledClose();
    self->end();
    beast::error_code ignored;
    beast::get_lowest_layer(self->ws_).socket().close(ignored);
  });
}

void WsSession::writeNext() {
  if (ended_) return;
  auto next = queue_.pop();
  if (!next) return;
  ws_.text(!next->binary);
  ws_.async_write(net::buffer(*next->payload), [self = shared_from_this(), payload = next->payload](
                                                   beast::error_code ec, std::size_t) {
    if (ec) return self->end();
    self->writeNext();
  });
}

void WsSession::shutdown() {
  net::post(strand_, [self = shared_from_this()] {
    if (self->ended_) return;
    self->end();
    if (!self->accepted_) {  // mid-handshake: no close frame to send
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
      return;
    }
    self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) {});
  });
}

void WsSession::end() {
  ended_ = true;
  stall_timer_.cancel();
  hub_->detach(*this);
}

}  // namespace apm::server
