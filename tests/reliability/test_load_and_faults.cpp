// A bounded load-and-fault run against the real server on loopback (ctest -L reliability): bad
// UTF-8 in paths, queries, bodies and WebSocket messages, foreign Origins and Hosts, a slowloris
// attack past the connection cap, 100 creations at once, and a short load. Every class asserts
// what each request got and that the server still answers after it; each prints its figures
// ("[ figures ] ...": what README's Reliability section quotes).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"
#include "apm/server/http_server.hpp"
#include "apm/server/ws_hub.hpp"
#include "../server/fake_backends.hpp"
#include "../server/http_client.hpp"
#include "../server/ws_client.hpp"

namespace apm::server {
namespace {

using test::request;
using Clock = std::chrono::steady_clock;

ServerConfig serverConfig(int max_http_connections) {
  ServerConfig c;
  c.port = 0;
  c.threads = 2;
  c.header_timeout_s = 2;
  c.max_http_connections = max_http_connections;
  c.max_websockets = 16;
  c.max_websockets_per_origin = 8;
  return c;
}

struct Server {
  explicit Server(int max_http_connections = 32)
      : hub(std::make_shared<WsHub>()),
        context(test::testContext(10000, 1000, 1, managerConfig(hub))),
        http(serverConfig(max_http_connections), makeApiRouter(context), hub) {
    http.start();
  }
  static EpisodeManagerConfig managerConfig(std::shared_ptr<WsHub> hub) {
    EpisodeManagerConfig c;
    c.max_active = 8;
    c.listeners.push_back(std::move(hub));
    return c;
  }
  std::uint16_t port() const { return http.port(); }
  bool answers() const { return request(port(), "GET", "/api/health").status == 200; }
  std::shared_ptr<WsHub> hub;
  ApiContext context;
  HttpServer http;
};

// How many requests of a class got each answer (an HTTP status, or what a WebSocket replied);
// printed as the class's figures.
struct Tally {
  explicit Tally(std::string what) : name(std::move(what)) {}
  Tally(const Tally&) = delete;
  Tally& operator=(const Tally&) = delete;
  std::string name;
  std::map<std::string, int> statuses;
  int tried = 0;
  void add(const std::string& answer) {
    ++tried;
    ++statuses[answer];
  }
  void add(int status) { add(std::to_string(status)); }
  ~Tally() {
    std::cout << "[ figures ] " << name << ": " << tried << " tried;";
    for (const auto& [status, n] : statuses) std::cout << " " << n << " x " << status;
    std::cout << std::endl;
  }
};

bool parses(const std::string& text) { return !nlohmann::json::parse(text, nullptr, false).is_discarded(); }

// Ill-formed UTF-8 of every kind: a lone lead, a cut sequence, an overlong form, a surrogate,
// past U+10FFFF, a stray continuation, bytes that never occur.
const std::vector<std::string> kBadUtf8{"\xff", "\xc3", "\xe2\x82", "\xf0\x9f\x98", "\xc0\xaf",
                                        "\xed\xa0\x80", "\xf4\x90\x80\x80", "\x80", "\xfe\xff",
                                        "a\xc3(b", "\xe0\x80\xaf"};

std::string percentEncoded(const std::string& bytes) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x80 && std::isalnum(b)) {
      out += c;
    } else {
      out += '%';
      out += hex[b >> 4];
      out += hex[b & 15];
    }
  }
  return out;
}

TEST(LoadAndFaults, BadUtf8InPathsQueriesAndBodies) {
  Server s;
  std::mt19937 rng(1);
  const auto bad = [&rng] { return kBadUtf8[rng() % kBadUtf8.size()]; };
  {
    Tally t("bad UTF-8 in a path");
    const std::vector<std::string> prefixes{"/api/", "/api/scenes/", "/api/episodes/", "/", "/js/"};
    for (int i = 0; i < 200; ++i) {
      const auto r = request(s.port(), "GET", prefixes[i % prefixes.size()] + percentEncoded(bad()));
      t.add(r.status);
      ASSERT_EQ(r.status, 400) << r.body;
      ASSERT_TRUE(parses(r.body)) << r.body;
    }
  }
  ASSERT_TRUE(s.answers());
  {
    Tally t("bad UTF-8 in a query");
    for (int i = 0; i < 200; ++i) {
      const std::string q = i % 2 ? "status=" + percentEncoded(bad()) : percentEncoded(bad()) + "=1";
      const auto r = request(s.port(), "GET", "/api/episodes?" + q);
      t.add(r.status);
      ASSERT_EQ(r.status, 400) << r.body;
      ASSERT_TRUE(parses(r.body)) << r.body;
    }
  }
  ASSERT_TRUE(s.answers());
  {
    Tally t("bad UTF-8 in a body");
    const std::vector<std::string> bodies{R"({"kind":"#","seed":1})", R"({"#":1})",
                                          R"({"scene":{"kind":"#","seed":1}})", R"(["#"])"};
    for (int i = 0; i < 200; ++i) {
      std::string body = bodies[i % bodies.size()];
      body.replace(body.find('#'), 1, bad());
      const auto r = request(s.port(), "POST", i % 2 ? "/api/scenes" : "/api/episodes", body);
      t.add(r.status);
      ASSERT_EQ(r.status, 400) << r.body;
      ASSERT_TRUE(parses(r.body)) << r.body;
    }
  }
  EXPECT_EQ(s.context.scenes->size(), 0U);
  EXPECT_TRUE(s.answers());
}

TEST(LoadAndFaults, WebSocketEchoesCutAtEveryOffset) {
  Server s;
  test::WsClient client(s.port());
  ASSERT_TRUE(client.connected());
  Tally t("WebSocket messages whose echo a cut would split");
  const std::vector<std::string> wide{"\xC3\xA9", "\xE2\x82\xAC", "\xF0\x9F\x98\x80"};
  for (std::size_t n = 100; n < 140; ++n)
    for (const std::string& w : wide) {
      const std::string filler(n, 'a');
      for (const std::string& text :
           {R"({"op":"subscribe","topic":")" + filler + w + R"("})", R"({"op":")" + filler + w + R"("})",
            R"({"op":"subscribe","topic":"render:episode-1:)" + filler.substr(0, n - 100 + 20) + w + R"("})"}) {
        client.sendText(text);
        const auto reply = client.read();
        t.add(!reply.ok ? "no reply" : parses(reply.data) ? "an error message" : "bad JSON");
        ASSERT_TRUE(reply.ok) << reply.error << " after " << text;
        ASSERT_EQ(nlohmann::json::parse(reply.data)["type"], "error") << reply.data;
      }
    }
  client.send({{"op", "ping"}});
  EXPECT_EQ(client.readJson()["type"], "pong");
  // Text that is not UTF-8 at all: the WebSocket protocol closes that session (1007), no other.
  test::WsClient rude(s.port());
  ASSERT_TRUE(rude.connected());
  rude.sendText("{\"op\":\"\xff\"}");
  EXPECT_FALSE(rude.read().ok);
  EXPECT_EQ(rude.closeCode(), 1007);
  client.send({{"op", "ping"}});
  EXPECT_EQ(client.readJson()["type"], "pong");
  EXPECT_TRUE(s.answers());
}

TEST(LoadAndFaults, ForeignOriginsAndHosts) {
  Server s;
  const std::string port = std::to_string(s.port());
  {
    Tally t("state changes from a foreign Origin");
    for (int i = 0; i < 100; ++i) {
      const std::string origin = i % 4 == 0 ? "null" : "http://site-" + std::to_string(i) + ".example";
      const auto r = request(s.port(), i % 2 ? "POST" : "DELETE", i % 2 ? "/api/scenes" : "/api/episodes/episode-1",
                             i % 2 ? R"({"kind":"simple","seed":1})" : "", {{"Origin", origin}});
      t.add(r.status);
      ASSERT_EQ(r.status, 403) << r.body;
    }
    for (int i = 0; i < 20; ++i) {
      const int status = test::WsClient(s.port(), "/ws", {{"Origin", "http://evil.example"}}).upgradeStatus();
      t.add(status);
      ASSERT_EQ(status, 403);
    }
  }
  EXPECT_EQ(s.context.scenes->size(), 0U);
  EXPECT_TRUE(s.answers());
  {
    Tally t("requests naming a foreign Host");
    for (int i = 0; i < 100; ++i) {
      const std::string host = i % 3 == 0 ? "127.0.0.1:" + std::to_string(s.port() + 1)
                                          : "rebind-" + std::to_string(i) + ".example:" + port;
      const auto r = request(s.port(), "GET", i % 2 ? "/api/episodes" : "/", "", {{"Host", host}});
      t.add(r.status);
      ASSERT_EQ(r.status, 421) << host;
    }
  }
  EXPECT_TRUE(s.answers());
}

// Sends half a request line, then nothing: a slowloris connection.
boost::asio::ip::tcp::socket slowConnection(boost::asio::io_context& ioc, std::uint16_t port) {
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  boost::asio::write(socket, boost::asio::buffer(std::string("GET /api/health HTTP/1.1\r\nHo")));
  return socket;
}

// What the server still sends (a 503 for one past the cap) until it closes; "?" when the end
// was not a close.
std::string untilClosed(boost::asio::ip::tcp::socket& socket) {
  std::string got;
  char chunk[512];
  boost::system::error_code ec;
  while (!ec) got.append(chunk, socket.read_some(boost::asio::buffer(chunk), ec));
  const bool closed = ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset;
  return closed ? got : "?";
}

TEST(LoadAndFaults, SlowlorisPastTheCapHoldsNoWebSocketAndOthersAreServed) {
  Server s(/*max_http_connections=*/32);
  test::WsClient watcher(s.port());  // a WebSocket open before the attack
  ASSERT_TRUE(watcher.connected());
  boost::asio::io_context ioc;
  std::vector<boost::asio::ip::tcp::socket> slow;
  const auto attack_start = Clock::now();
  for (int i = 0; i < 48; ++i) slow.push_back(slowConnection(ioc, s.port()));  // 16 past the cap
  for (int i = 0; i < 200 && s.http.openHttpConnections() < 32; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  Tally t("slowloris: 48 connections that never finish their headers, cap 32; then requests");
  EXPECT_EQ(s.http.openHttpConnections(), 32);
  EXPECT_EQ(s.http.openWebSockets(), 1);  // the attack holds no WebSocket slot
  watcher.send({{"op", "ping"}});
  EXPECT_EQ(watcher.readJson()["type"], "pong");  // the WebSocket is served all along
  const int fresh = request(s.port(), "GET", "/api/health").status;  // within the first second
  t.add(fresh);
  EXPECT_EQ(fresh, 503);
  // Past a second, each new request makes room by dropping the oldest slow connection.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100) - (Clock::now() - attack_start));
  for (int i = 0; i < 20; ++i) {
    const int status = request(s.port(), "GET", "/api/health").status;
    t.add(status);
    EXPECT_EQ(status, 200) << i;
  }
  // Past the header deadline every slow connection has been dropped: those past the cap were
  // told 503 at once, the others get no answer.
  int told_503 = 0;
  for (auto& socket : slow) {
    const std::string got = untilClosed(socket);
    EXPECT_NE(got, "?");
    told_503 += got.rfind("HTTP/1.1 503", 0) == 0 ? 1 : 0;
    EXPECT_TRUE(got.empty() || got.rfind("HTTP/1.1 503", 0) == 0) << got;
  }
  EXPECT_EQ(told_503, 16);
  const double dropped_after_s = std::chrono::duration<double>(Clock::now() - attack_start).count();
  std::cout << "[ figures ] slowloris: every slow connection dropped within " << dropped_after_s
            << " s (header deadline 2 s)" << std::endl;
  EXPECT_LT(dropped_after_s, 4.0);
  EXPECT_EQ(s.http.openWebSockets(), 1);
  EXPECT_TRUE(s.answers());
}

TEST(LoadAndFaults, HundredCreationsAtOnceStoreNoSceneForTheRefused) {
  Server s(/*max_http_connections=*/128);
  std::mutex m;
  Tally t("100 episode creations at once (8 may be active)");
  std::vector<std::thread> clients;
  for (int i = 0; i < 100; ++i)
    clients.emplace_back([&, i] {
      const auto r = request(s.port(), "POST", "/api/episodes",
                             R"({"scene": {"kind": "simple", "seed": )" + std::to_string(i) +
                                 R"(}, "manual": true})");
      std::lock_guard lock(m);
      t.add(r.status);
    });
  for (auto& c : clients) c.join();
  EXPECT_EQ(t.statuses["201"], 8);
  EXPECT_EQ(t.statuses["429"], 92);
  EXPECT_EQ(s.context.scenes->size(), 8U);  // the refused left none behind
  EXPECT_TRUE(s.answers());
}

TEST(LoadAndFaults, AShortLoadKeepsLatencyLow) {
  Server s;
  constexpr int kThreads = 4;
  constexpr int kPerThread = 250;
  std::vector<std::vector<double>> ms(kThreads);
  std::vector<std::thread> clients;
  std::atomic<int> failed{0};
  const auto start = Clock::now();
  for (int i = 0; i < kThreads; ++i)
    clients.emplace_back([&, i] {
      for (int k = 0; k < kPerThread; ++k) {
        const auto t0 = Clock::now();
        const char* path = k % 2 ? "/api/health" : "/api/episodes?limit=5";
        if (request(s.port(), "GET", path).status != 200) ++failed;
        ms[i].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
    });
  for (auto& c : clients) c.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<double> all;
  for (const auto& v : ms) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  const auto at = [&all](double q) {
    return all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))];
  };
  std::cout << "[ figures ] short load: " << all.size() << " GETs from " << kThreads
            << " clients (a connection each) in " << seconds << " s: p50 " << at(0.5) << " ms, p99 "
            << at(0.99) << " ms, max " << all.back() << " ms" << std::endl;
  EXPECT_EQ(failed.load(), 0);
  EXPECT_LT(at(0.99), 250.0);  // loose: the machine is shared
  EXPECT_TRUE(s.answers());
}

}  // namespace
}  // namespace apm::server
