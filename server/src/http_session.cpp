#include "http_session.hpp"

#include <boost/beast/websocket.hpp>

#include "apm/server/http_answer.hpp"
#include "apm/server/utf8.hpp"
#include "ws_session.hpp"

namespace apm::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// After a final answer: how long, and how much, of what the client still sends is read and
// dropped before the socket closes (closing with unread data would reset the connection, and
// the client might lose the answer).
constexpr auto kLinger = std::chrono::seconds(2);
constexpr std::size_t kMaxDrainBytes = 1 << 20;

std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }

HttpAnswerContext answerContext(const HttpContext& c) {
  return {c.config, c.router, c.site, c.hub != nullptr};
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
  limitRequestParser(*parser_, context_.config.body_limit_bytes);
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
  head_ = parser_->get().method() == http::verb::head;
  if (auto refused = refuseRequestHead(answerContext(context_), *parser_, target_))
    return finish(*refused);
  try {
    if (beast::websocket::is_upgrade(parser_->get())) return upgrade();
    readBody();
  } catch (const std::exception&) {
    finish(internalError());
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
  write(answerRequest(answerContext(context_), parser_->get(), target_), keep_alive);
}

// Hands the connection to a WebSocket session, or refuses it with a JSON error.
void HttpSession::upgrade() {
  const auto& req = parser_->get();
  if (auto refused = refuseUpgrade(answerContext(context_), req, target_, context_.closing))
    return finish(*refused);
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
  const auto answer = answerReadFailure(ec, context_.config.body_limit_bytes);
  if (!answer) return closeNow();
  finish(*answer);
}

void HttpSession::write(const Response& response, bool keep_alive) {
  auto full = httpResponse(response, keep_alive);
  if (head_)  // the headers a GET would get (its Content-Length too), no body
    return send(std::make_shared<http::response<http::empty_body>>(std::move(full.base())),
                keep_alive);
  send(std::make_shared<http::response<http::string_body>>(std::move(full)), keep_alive);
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
