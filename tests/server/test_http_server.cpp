// The HTTP server against a real client over loopback: routing, JSON errors, limits, static
// files without escape, the token, shutdown.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"
#include "apm/server/http_server.hpp"
#include "fake_backends.hpp"
#include "route_checks.hpp"
#include "http_client.hpp"

namespace apm::server {
namespace {

using test::request;
namespace fs = std::filesystem;

ServerConfig testConfig() {
  ServerConfig c;
  c.port = 0;
  c.threads = 2;
  return c;
}

struct RunningServer {
  explicit RunningServer(ServerConfig config = testConfig(),
                         std::shared_ptr<const Router> router = makeApiRouter(test::testContext()))
      : http(std::move(config), std::move(router)) {
    http.start();
  }
  HttpServer http;
  std::uint16_t port() const { return http.port(); }
};

std::string errorCode(const test::ClientResponse& r) {
  return nlohmann::json::parse(r.body)["error"]["code"].get<std::string>();
}

TEST(HttpServer, HealthAnswersJsonWithVersionAndCommit) {
  RunningServer s;
  ASSERT_GT(s.port(), 0);
  const auto r = request(s.port(), "GET", "/api/health");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["version"], "9.9");
  EXPECT_EQ(j["commit"], "abc");
  EXPECT_GE(j["uptime_s"].get<double>(), 0.0);
}

TEST(HttpServer, UnknownPathsAndMethodsAreJsonErrors) {
  RunningServer s;
  auto r = request(s.port(), "GET", "/api/nothing/here");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(errorCode(r), "not_found");
  r = request(s.port(), "POST", "/api/health", "{}");
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(errorCode(r), "method_not_allowed");
  r = request(s.port(), "GET", "/api/health%zz");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(errorCode(r), "bad_request");
}

TEST(HttpServer, ABodyOverTheLimitIs413AndTheServerGoesOn) {
  ServerConfig c = testConfig();
  c.body_limit_bytes = 4096;
  RunningServer s(c);
  const auto r = request(s.port(), "POST", "/api/health", std::string(100'000, 'x'));
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(errorCode(r), "payload_too_large");
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);
}

TEST(HttpServer, GarbageIs400AndTheServerGoesOn) {
  RunningServer s;
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), s.port()});
  boost::asio::write(socket, boost::asio::buffer(std::string("NOT HTTP AT ALL\r\n\r\n")));
  std::string reply(256, '\0');
  boost::system::error_code ec;
  const std::size_t n = socket.read_some(boost::asio::buffer(reply), ec);
  EXPECT_EQ(reply.substr(0, std::min<std::size_t>(n, 12)), "HTTP/1.1 400");
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);
}

TEST(HttpServer, AnIdleConnectionIsClosedAfterTheHeaderTimeout) {
  ServerConfig c = testConfig();
  c.header_timeout_s = 1;
  RunningServer s(c);
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), s.port()});
  const auto t0 = std::chrono::steady_clock::now();
  char byte = 0;
  boost::system::error_code ec;
  socket.read_some(boost::asio::buffer(&byte, 1), ec);  // blocks until the server closes
  EXPECT_TRUE(ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset)
      << ec.message();
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited_s, 0.9);
  EXPECT_LT(waited_s, 30.0);
}

TEST(HttpServer, ConnectionsPastTheCapAre503) {
  ServerConfig c = testConfig();
  c.max_http_connections = 1;
  RunningServer s(c);
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket holder(ioc);  // holds the only connection open
  holder.connect({boost::asio::ip::make_address("127.0.0.1"), s.port()});
  for (int i = 0; i < 200 && s.http.openHttpConnections() < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(s.http.openHttpConnections(), 1);
  const auto r = request(s.port(), "GET", "/api/health");
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(errorCode(r), "too_many_connections");
  holder.close();
  for (int i = 0; i < 200 && s.http.openHttpConnections() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);
}

TEST(HttpServer, AtTheCapAConnectionSlowWithItsHeadersMakesRoom) {
  ServerConfig c = testConfig();
  c.max_http_connections = 2;
  RunningServer s(c);
  boost::asio::io_context ioc;
  std::vector<boost::asio::ip::tcp::socket> slow;
  for (int i = 0; i < 2; ++i) {  // both send half a request line, and no more
    slow.emplace_back(ioc);
    slow.back().connect({boost::asio::ip::make_address("127.0.0.1"), s.port()});
    boost::asio::write(slow.back(), boost::asio::buffer(std::string("GET /api/health HT")));
  }
  for (int i = 0; i < 200 && s.http.openHttpConnections() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(request(s.port(), "GET", "/api/health").status, 503);  // too fresh to be dropped
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);  // one of them made room
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);  // and the other
}

TEST(HttpServer, HeadersMustArriveBeforeTheHeaderDeadline) {
  ServerConfig c = testConfig();
  c.header_timeout_s = 1;
  RunningServer s(c);
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), s.port()});
  const auto t0 = std::chrono::steady_clock::now();
  for (const char* part : {"GET /api/health HTTP/1.1\r\n", "Host: 127.0.0.1\r\n", "X-Slow: 1\r\n"}) {
    boost::asio::write(socket, boost::asio::buffer(std::string(part)));  // a slowloris trickle
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  }
  char byte = 0;
  boost::system::error_code ec;
  socket.read_some(boost::asio::buffer(&byte, 1), ec);  // dropped without an answer
  EXPECT_TRUE(ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset)
      << ec.message();
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited_s, 0.9);
  EXPECT_LT(waited_s, 5.0);
  EXPECT_EQ(request(s.port(), "GET", "/api/health").status, 200);
}

struct WebRoot {
  WebRoot() {
    root = fs::temp_directory_path() / ("apm_web_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "web" / "js");
    std::ofstream(root / "web" / "index.html") << "<html>ui</html>";
    std::ofstream(root / "web" / "js" / "app.js") << "console.log(1)";
    std::ofstream(root / "secret.txt") << "outside";
    fs::create_symlink(root / "secret.txt", root / "web" / "link.txt");
  }
  ~WebRoot() { fs::remove_all(root); }
  fs::path root;
};

TEST(HttpServer, ServesTheWebFolderWithMimeTypesAndNoEscape) {
  const WebRoot web;
  ServerConfig c = testConfig();
  c.web_dir = (web.root / "web").string();
  RunningServer s(c);
  auto r = request(s.port(), "GET", "/");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(r.body, "<html>ui</html>");
  r = request(s.port(), "GET", "/js/app.js");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/javascript");
  for (const char* escape : {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt",
                             "/link.txt", "/missing.js"}) {
    r = request(s.port(), "GET", escape);
    EXPECT_EQ(r.status, 404) << escape;
    EXPECT_EQ(r.body.find("outside"), std::string::npos) << escape;
  }
  EXPECT_EQ(request(s.port(), "DELETE", "/js/app.js").status, 405);
}

TEST(HttpServer, WithoutAWebFolderTheIndexLinksTheApiDocument) {
  RunningServer s;
  const auto r = request(s.port(), "GET", "/");
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("/api/openapi.json"), std::string::npos);
  const auto doc = request(s.port(), "GET", "/api/openapi.json");
  EXPECT_EQ(doc.status, 200);
  EXPECT_EQ(nlohmann::json::parse(doc.body)["openapi"], "3.1.0");
}

TEST(HttpServer, WithATokenEveryRouteButHealthNeedsIt) {
  auto router = std::make_shared<Router>();
  router->add("POST", "/api/things", [](const Request& r) { return Response{201, "application/json", r.body}; });
  router->add("GET", "/api/things", [](const Request&) { return Response{200, "application/json", "[]"}; });
  router->add("GET", "/api/open", [](const Request&) { return Response{200, "application/json", "{}"}; },
              Access::Open);
  const WebRoot web;
  ServerConfig c = testConfig();
  c.token = "s3cret";
  c.web_dir = (web.root / "web").string();
  RunningServer s(c, router);
  const std::map<std::string, std::string> json{{"Content-Type", "application/json"}};
  auto r = request(s.port(), "POST", "/api/things", "{}", json);
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(errorCode(r), "unauthorized");
  r = request(s.port(), "POST", "/api/things", "{}",
              {{"Authorization", "Bearer wrong"}, {"Content-Type", "application/json"}});
  EXPECT_EQ(r.status, 401);
  r = request(s.port(), "POST", "/api/things", "{\"a\":1}",
              {{"Authorization", "Bearer s3cret"}, {"Content-Type", "application/json"}});
  EXPECT_EQ(r.status, 201);
  EXPECT_EQ(r.body, "{\"a\":1}");
  // Reading needs it too: the header, or the query for what a browser loads without headers.
  EXPECT_EQ(request(s.port(), "GET", "/api/things").status, 401);
  EXPECT_EQ(request(s.port(), "GET", "/api/things", "", {{"Authorization", "Bearer s3cret"}}).status, 200);
  EXPECT_EQ(request(s.port(), "GET", "/api/things?access_token=s3cret").status, 200);
  EXPECT_EQ(request(s.port(), "GET", "/api/things?access_token=s3cre").status, 401);
  // ... but only there: a state change in a query would end up in logs and histories.
  EXPECT_EQ(request(s.port(), "POST", "/api/things?access_token=s3cret", "{}", json).status, 401);
  EXPECT_EQ(request(s.port(), "GET", "/api/open").status, 200);
  EXPECT_EQ(request(s.port(), "GET", "/").status, 200);  // the UI's files: it asks for the token
  EXPECT_EQ(request(s.port(), "GET", "/js/app.js").status, 200);
}

TEST(HttpServer, AHandlerThatThrowsIs500AndTheServerGoesOn) {
  auto router = std::make_shared<Router>();
  router->add("GET", "/api/boom", [](const Request&) -> Response { throw std::logic_error("bug"); });
  router->add("GET", "/api/ok", [](const Request&) { return Response{200, "application/json", "{}"}; });
  RunningServer s(testConfig(), router);
  const auto r = request(s.port(), "GET", "/api/boom");
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(errorCode(r), "internal");
  EXPECT_EQ(request(s.port(), "GET", "/api/ok").status, 200);
}

TEST(HttpServer, StopReturnsWithAClientConnectedAndFreesThePort) {
  auto s = std::make_unique<RunningServer>();
  const std::uint16_t port = s->port();
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket idle(ioc);
  idle.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  s->http.stop();
  s->http.stop();  // idempotent
  EXPECT_THROW(s->http.start(), std::logic_error);
  ServerConfig again = testConfig();
  again.port = port;
  RunningServer rebound(again);  // the port is free again, with the stopped server still alive
  EXPECT_EQ(request(rebound.port(), "GET", "/api/health").status, 200);
  s.reset();
}

TEST(HttpServer, AnUnusableConfigOrAddressIsAnError) {
  ServerConfig c = testConfig();
  c.threads = 0;
  EXPECT_THROW(HttpServer(c, makeApiRouter(test::testContext())), std::invalid_argument);
  c = testConfig();
  c.host = "not-an-address";
  HttpServer http(c, makeApiRouter(test::testContext()));
  EXPECT_THROW(http.start(), std::runtime_error);
}

TEST(ApiDocument, ListsExactlyTheRoutesTheRouterServes) {
  const ApiContext context = test::testContext();
  const auto router = makeApiRouter(context);
  const nlohmann::json doc = openApiDocument(context.info);
  const auto listed = test::documentedRoutes(doc["paths"]);
  const std::set<std::pair<std::string, std::string>> documented(listed.begin(), listed.end());
  std::set<std::pair<std::string, std::string>> served;
  for (const auto& route : router->routes()) served.insert(route);
  EXPECT_EQ(documented, served);
}

// A client written from the document alone needs every answer's schema: JSON (errors the Error
// schema), a PNG's media type, or no body (204); the shared views come from schema/.
TEST(ApiDocument, EveryAnswerOfEveryOperationHasItsSchema) {
  const nlohmann::json doc = openApiDocument(test::testContext().info);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  for (const auto& [path, methods] : doc["paths"].items())
    for (const auto& [method, op] : methods.items()) {
      EXPECT_TRUE(op["responses"].contains("200") || op["responses"].contains("201") ||
                  op["responses"].contains("204")) << method << " " << path;
      for (const auto& [status, response] : op["responses"].items()) {
        if (status == "204") continue;
        ASSERT_TRUE(response.contains("content")) << method << " " << path << " " << status;
        for (const auto& [type, media] : response["content"].items())
          EXPECT_TRUE(media.contains("schema")) << method << " " << path << " " << status << " " << type;
        if (status[0] != '2') {
          EXPECT_EQ(response["content"]["application/json"]["schema"]["$ref"], "#/components/schemas/Error")
              << method << " " << path << " " << status;
        }
      }
    }
  const auto& schemas = doc["components"]["schemas"];
  for (const char* shared : {"EpisodeView", "StepSnapshot", "WsServerMessage"})
    EXPECT_TRUE(schemas.contains(shared)) << shared;
  EXPECT_EQ(schemas["EpisodeView"]["properties"]["last_snapshot"]["oneOf"][1]["$ref"],
            "#/components/schemas/StepSnapshot");
  EXPECT_FALSE(schemas["StepSnapshot"].contains("$id"));
}

TEST(AsyncApiDocument, DescribesEveryServerMessageWithTheSharedPayloads) {
  const nlohmann::json doc = asyncApiDocument(test::testContext().info);
  EXPECT_EQ(doc["asyncapi"], "2.6.0");
  const auto& messages = doc["components"]["messages"];
  for (const char* type : {"step", "episode", "subscription", "pong", "error", "dropped", "sweep"})
    EXPECT_EQ(messages[type]["payload"]["$ref"],
              std::string("#/components/schemas/WsServerMessage/$defs/") + type) << type;
  EXPECT_EQ(messages["render"]["payload"]["format"], "binary");
  EXPECT_EQ(doc["components"]["schemas"]["WsServerMessage"]["$defs"]["step"]["properties"]["snapshot"]["$ref"],
            "#/components/schemas/StepSnapshot");
}

TEST(ServerConfigJson, ReadsFieldsAndNamesTheBadOne) {
  const ServerConfig c = serverConfigFromJson(nlohmann::json::parse(R"({"port": 0, "token": "t"})"));
  EXPECT_EQ(c.port, 0);
  EXPECT_EQ(c.token, "t");
  EXPECT_EQ(c.host, "127.0.0.1");
  auto message = [](const char* text) {
    try {
      (void)serverConfigFromJson(nlohmann::json::parse(text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"port": 70000})").find("port"), std::string::npos);
  EXPECT_NE(message(R"({"port": "80"})").find("port"), std::string::npos);
  EXPECT_NE(message(R"({"colour": 1})").find("colour"), std::string::npos);
  EXPECT_NE(message(R"([1])").find("object"), std::string::npos);
}

}  // namespace
}  // namespace apm::server
