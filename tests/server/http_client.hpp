#pragma once
// A real HTTP/1.1 client (Boost.Beast, synchronous) for the server tests. It names the server in
// Host and sends a body as JSON, as the UI does; `headers` override either (an empty value: the
// header is left out).
#include <map>
#include <string>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace apm::server::test {

struct ClientResponse {
  int status = 0;
  std::string content_type;
  std::string body;
};

inline ClientResponse request(std::uint16_t port, const std::string& method,
                              const std::string& target, const std::string& body = {},
                              const std::map<std::string, std::string>& headers = {}) {
  namespace beast = boost::beast;
  namespace http = beast::http;
  boost::asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req(http::string_to_verb(method), target, 11);
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));  // the server checks it
  if (!body.empty()) req.set(http::field::content_type, "application/json");  // as the UI does
  for (const auto& [k, v] : headers) {
    if (v.empty())
      req.erase(k);  // {"Content-Type", ""}: send none
    else
      req.set(k, v);
  }
  req.body() = body;
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  beast::error_code ec;
  http::read(stream, buffer, res, ec);
  if (ec) return {0, "", "client read error: " + ec.message()};
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]),
          res.body()};
}

// What a raw client gets back for the bytes it sends, written by hand (up to the server's close).
inline std::string rawExchange(std::uint16_t port, const std::string& text) {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  boost::asio::write(socket, boost::asio::buffer(text));
  std::string reply;
  boost::system::error_code ec;
  char chunk[4096];
  while (!ec) reply.append(chunk, socket.read_some(boost::asio::buffer(chunk), ec));
  return reply;
}

}  // namespace apm::server::test
