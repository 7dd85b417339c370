#pragma once
// A real WebSocket client (Boost.Beast) for the server tests: connects and upgrades on /ws,
// sends text or binary messages, and reads the next message with a timeout.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace apm::server::test {

struct WsReceived {
  bool ok = false;  // false: the connection ended or the read timed out (see error)
  bool binary = false;
  std::string data;
  std::string error;
  [[nodiscard]] nlohmann::json json() const { return nlohmann::json::parse(data); }
};

class WsClient {
 public:
  using Headers = std::map<std::string, std::string>;

  // Connects and upgrades; `upgradeStatus()` is 101 on success, else the server's HTTP status
  // (0 when the connection itself failed). receive_buffer_bytes > 0 shrinks the socket's
  // receive buffer, so a client that does not read pushes back on the server sooner.
  explicit WsClient(std::uint16_t port, const std::string& target = "/ws",
                    const Headers& headers = {}, int receive_buffer_bytes = 0)
      : ws_(ioc_) {
    namespace net = boost::asio;
    namespace beast = boost::beast;
    namespace websocket = beast::websocket;
    auto& socket = beast::get_lowest_layer(ws_).socket();
    beast::error_code ec;
    socket.open(net::ip::tcp::v4(), ec);
    if (!ec && receive_buffer_bytes > 0)
      socket.set_option(net::socket_base::receive_buffer_size(receive_buffer_bytes), ec);
    if (!ec) socket.connect({net::ip::make_address("127.0.0.1"), port}, ec);
    if (ec) return;
    socket.set_option(net::ip::tcp::no_delay(true), ec);
    ws_.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
      for (const auto& [k, v] : headers) req.set(k, v);
    }));
    // Asynchronous: only then does Beast hand back a declined upgrade's response.
    websocket::response_type res;
    ws_.async_handshake(res, "127.0.0.1:" + std::to_string(port), target,
                        [&ec](beast::error_code e) { ec = e; });
    ioc_.run();
    status_ = static_cast<int>(res.result_int());
    if (ec && status_ == 101) status_ = 0;
  }

  [[nodiscard]] int upgradeStatus() const { return status_; }
  [[nodiscard]] bool connected() const { return status_ == 101; }

  void sendText(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }
  void sendBinary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(boost::asio::buffer(bytes));
  }
  void send(const nlohmann::json& message) { sendText(message.dump()); }

  // The next message, or !ok once the timeout passes or the connection ends. A timed-out
  // client is unusable afterwards (the read was cancelled mid-frame).
  WsReceived read(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    namespace beast = boost::beast;
    WsReceived out;
    beast::error_code result;
    bool done = false;
    buffer_.clear();
    ws_.async_read(buffer_, [&](beast::error_code ec, std::size_t) {
      result = ec;
      done = true;
    });
    ioc_.restart();
    ioc_.run_for(timeout);
    if (!done) {
      beast::get_lowest_layer(ws_).cancel();
      ioc_.restart();
      ioc_.run();
      out.error = "timed out";
      return out;
    }
    if (result) {
      out.error = result.message();
      return out;
    }
    out.ok = true;
    out.binary = ws_.got_binary();
    out.data = beast::buffers_to_string(buffer_.data());
    return out;
  }
  // The next text message as JSON (null when none came).
  nlohmann::json readJson(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const WsReceived r = read(timeout);
    return r.ok && !r.binary ? r.json() : nlohmann::json();
  }
  // The close frame's code once read() has reported the connection closed.
  [[nodiscard]] int closeCode() const { return static_cast<int>(ws_.reason().code); }

 private:
  boost::asio::io_context ioc_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  int status_ = 0;
};

}  // namespace apm::server::test
