// Requests that used to end the process (invalid UTF-8 echoed into an error, a code point cut in
// two) and other malformed targets, against a real client: each gets a JSON error that parses,
// and the server answers the next request. Also HEAD on a static file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"
#include "apm/server/http_server.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"
#include "ws_client.hpp"

namespace apm::server {
namespace {

using test::rawExchange;
using test::request;
namespace fs = std::filesystem;

struct Server {
  explicit Server(std::string web_dir = {})
      : hub(std::make_shared<WsHub>()), http(config(std::move(web_dir)), makeApiRouter(test::testContext()), hub) {
    http.start();
  }
  static ServerConfig config(std::string web_dir) {
    ServerConfig c;
    c.port = 0;
    c.web_dir = std::move(web_dir);
    return c;
  }
  std::uint16_t port() const { return http.port(); }
  bool answers() const { return request(port(), "GET", "/api/health").status == 200; }
  std::shared_ptr<WsHub> hub;
  HttpServer http;
};

// A JSON error with this status whose body parses (so it was dumped without a throw).
void expectJsonError(const test::ClientResponse& r, int status, const std::string& what) {
  EXPECT_EQ(r.status, status) << what << ": " << r.body;
  EXPECT_EQ(r.content_type, "application/json") << what;
  const auto j = nlohmann::json::parse(r.body, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << what << ": " << r.body;
  EXPECT_TRUE(j["error"]["message"].is_string()) << what;
}


TEST(HttpFaults, InvalidUtf8InAPathOrQueryIs400AndTheServerGoesOn) {
  Server s;
  for (const char* target : {"/api/%ff", "/api/%C3", "/%ff", "/api/episodes?status=%ff",
                             "/api/episodes?%fe%ff=1", "/api/scenes/%F0%9F", "/api/%ED%A0%80"}) {
    expectJsonError(request(s.port(), "GET", target), 400, target);
    ASSERT_TRUE(s.answers()) << target;
  }
  // The bytes raw in the request line, not escaped.
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port()) + "\r\n";
  const std::string reply =
      rawExchange(s.port(), "GET /api/\xff\xfe HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 400") << reply;
  const auto body = reply.substr(reply.find("\r\n\r\n") + 4);
  EXPECT_FALSE(nlohmann::json::parse(body, nullptr, false).is_discarded()) << body;
  EXPECT_TRUE(s.answers());
}

TEST(HttpFaults, InvalidUtf8InABodyIs400AndTheServerGoesOn) {
  Server s;
  for (const std::string& body : {std::string(R"({"kind":")") + "\xff" + R"(","seed":1})",
                                 std::string(R"({"kind":"simple","seed":1,")") + "\xc3" + R"(":2})",
                                 std::string("\xef\xbb\xbf\xff")}) {
    expectJsonError(request(s.port(), "POST", "/api/scenes", body), 400, body);
    expectJsonError(request(s.port(), "POST", "/api/episodes", R"({"scene": )" + body + "}"), 400, body);
    expectJsonError(request(s.port(), "POST", "/api/sweeps", body), 400, body);
    ASSERT_TRUE(s.answers()) << body;
  }
}

TEST(HttpFaults, NulAndEncodedSeparatorsInAPathAre400) {
  Server s;
  for (const char* target : {"/api/%00", "/api/scenes/scene-1%00", "/api/scenes%2fscene-1",
                             "/api/scenes%2Fscene-1", "/%5c..%5csecret", "/api/x%5Cy"})
    expectJsonError(request(s.port(), "GET", target), 400, target);
  EXPECT_TRUE(s.answers());
}

TEST(HttpFaults, AWebSocketEchoCutInsideACodePointIsCleanAndTheSessionGoesOn) {
  Server s;
  test::WsClient client(s.port());
  ASSERT_TRUE(client.connected());
  const std::string cut_after_127 = std::string(127, 'a') + "\xC3\xA9";  // é straddles byte 128
  const std::string cut_after_31 = std::string(31, 'a') + "\xE2\x82\xAC";  // € straddles byte 32
  for (const std::string& text :
       {R"({"op":"subscribe","topic":")" + cut_after_127 + R"("})",
        R"({"op":")" + cut_after_127 + R"("})",
        R"({"op":"unsubscribe","topic":")" + cut_after_127 + R"("})",
        R"({"op":"subscribe","topic":"render:episode-1:)" + cut_after_31 + R"("})",
        R"({"op":"subscribe","topic":"episode:)" + cut_after_127 + R"("})"}) {
    client.sendText(text);
    const auto reply = client.read();
    ASSERT_TRUE(reply.ok) << reply.error << " after " << text;
    const auto j = nlohmann::json::parse(reply.data, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << reply.data;
    EXPECT_EQ(j["type"], "error") << reply.data;
  }
  client.send({{"op", "ping"}});
  EXPECT_EQ(client.readJson()["type"], "pong");
  EXPECT_TRUE(s.answers());
}

TEST(HttpFaults, HeadOnAStaticFileSendsTheHeadersAlone) {
  const fs::path dir = fs::temp_directory_path() / ("apm_head_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "index.html") << "<html>0123456789</html>";
  Server s(dir.string());
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port()) + "\r\n";
  const std::string reply =
      rawExchange(s.port(), "HEAD /index.html HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 200") << reply;
  const std::size_t end = reply.find("\r\n\r\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(reply.size(), end + 4) << "a body came: " << reply.substr(end + 4);
  EXPECT_NE(reply.find("Content-Length: 23"), std::string::npos) << reply;  // what GET would send
  EXPECT_NE(reply.find("Content-Type: text/html"), std::string::npos) << reply;
  EXPECT_EQ(request(s.port(), "GET", "/index.html").body, "<html>0123456789</html>");
  fs::remove_all(dir);
}

TEST(HttpFaults, AHandlerThrowingAnythingIs500AndTheServerGoesOn) {
  auto router = std::make_shared<Router>();
  router->add("GET", "/api/int", [](const Request&) -> Response { throw 7; });
  router->add("GET", "/api/bad-text", [](const Request&) -> Response {
    throw std::runtime_error("echoing \xff\xfe from somewhere");
  });
  router->add("GET", "/api/bad-body", [](const Request&) {
    return Response{200, "application/json", nlohmann::json{{"x", "\xff"}}.dump()};  // throws
  });
  ServerConfig c = Server::config({});
  HttpServer http(c, router);
  http.start();
  for (const char* path : {"/api/int", "/api/bad-text", "/api/bad-body"}) {
    expectJsonError(request(http.port(), "GET", path), 500, path);
  }
  EXPECT_EQ(request(http.port(), "GET", "/api/nothing").status, 404);
}

}  // namespace
}  // namespace apm::server
