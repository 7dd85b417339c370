// The site checks against a real client: a foreign Host is 421 (missing or doubled 400), a foreign
// Origin cannot change state or open a WebSocket (403), listed ones can, and a body must be sent
// as JSON (415); the server answers on after each.
#include <gtest/gtest.h>

#include <map>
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

struct Server {
  explicit Server(ServerConfig config = base())
      : hub(std::make_shared<WsHub>()), http(std::move(config), makeApiRouter(test::testContext()), hub) {
    http.start();
  }
  static ServerConfig base() {
    ServerConfig c;
    c.port = 0;
    return c;
  }
  std::uint16_t port() const { return http.port(); }
  std::string own() const { return "http://127.0.0.1:" + std::to_string(port()); }
  std::shared_ptr<WsHub> hub;
  HttpServer http;
};

const std::string kScene = R"({"kind": "simple", "seed": 1})";
const std::map<std::string, std::string> kJson{{"Content-Type", "application/json"}};

std::string codeOf(const test::ClientResponse& r) {
  return nlohmann::json::parse(r.body)["error"]["code"].get<std::string>();
}


TEST(SiteChecks, AForeignHostIs421AndAMissingOrDoubleOne400) {
  Server s;
  auto r = request(s.port(), "GET", "/api/health", "", {{"Host", "evil.example:" + std::to_string(s.port())}});
  EXPECT_EQ(r.status, 421);
  EXPECT_EQ(codeOf(r), "misdirected_request");
  EXPECT_EQ(request(s.port(), "GET", "/", "", {{"Host", "rebound.example"}}).status, 421);  // static too
  EXPECT_EQ(request(s.port(), "GET", "/api/health", "", {{"Host", "localhost:" + std::to_string(s.port())}}).status, 200);
  EXPECT_EQ(rawExchange(s.port(), "GET /api/health HTTP/1.1\r\nConnection: close\r\n\r\n").substr(0, 12),
            "HTTP/1.1 400");
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port()) + "\r\n";
  EXPECT_EQ(rawExchange(s.port(), "GET /api/health HTTP/1.1\r\n" + host + host + "Connection: close\r\n\r\n")
                .substr(0, 12),
            "HTTP/1.1 400");
  EXPECT_EQ(test::WsClient(s.port(), "/ws", {{"Host", "evil.example"}}).upgradeStatus(), 421);
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);
}

TEST(SiteChecks, AForeignOriginCannotChangeStateOrOpenAWebSocket) {
  Server s;
  auto with = [](std::string origin) {
    auto h = kJson;
    h["Origin"] = std::move(origin);
    return h;
  };
  auto r = request(s.port(), "POST", "/api/scenes", kScene, with("http://evil.example"));
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(codeOf(r), "forbidden");
  EXPECT_EQ(request(s.port(), "POST", "/api/stop", "", {{"Origin", "null"}}).status, 403);
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene, with(s.own())).status, 201);
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene, kJson).status, 201);  // curl's way
  EXPECT_EQ(test::WsClient(s.port(), "/ws", {{"Origin", "http://evil.example"}}).upgradeStatus(), 403);
  test::WsClient same(s.port(), "/ws", {{"Origin", s.own()}});
  ASSERT_TRUE(same.connected());
  same.send({{"op", "ping"}});
  EXPECT_EQ(same.readJson()["type"], "pong");
}

TEST(SiteChecks, ListedHostsAndOriginsAreTrusted) {
  ServerConfig c = Server::base();
  c.allowed_hosts = {"robot.local"};
  c.allowed_origins = {"https://ui.example"};
  Server s(c);
  auto h = kJson;
  h["Host"] = "robot.local";
  h["Origin"] = "https://ui.example";
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene, h).status, 201);
  h["Origin"] = "https://other.example";
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene, h).status, 403);
}

TEST(SiteChecks, ABodyMustBeSentAsJson) {
  Server s;
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data",
                           "application/jsonx"}) {
    const auto r = request(s.port(), "POST", "/api/scenes", kScene, {{"Content-Type", type}});
    EXPECT_EQ(r.status, 415) << type;
    EXPECT_EQ(codeOf(r), "unsupported_media_type") << type;
  }
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene, {{"Content-Type", ""}}).status, 415);
  EXPECT_EQ(request(s.port(), "POST", "/api/scenes", kScene,
                    {{"Content-Type", "Application/JSON; charset=utf-8"}})
                .status,
            201);
  EXPECT_EQ(request(s.port(), "POST", "/api/stop").status, 200);  // no body, no type needed
}

}  // namespace
}  // namespace apm::server
