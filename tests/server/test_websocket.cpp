// The WebSocket endpoint against a real client over loopback: subscriptions to one episode, to
// all, to a sweep; bad messages; the token; binary frames; a client that stops reading (bounded
// queue, latest wins, told what it lost, the planner unslowed); shutdown. Also the send queue
// and the binary frame layout on their own.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "apm/server/http_server.hpp"
#include "apm/server/ws_frame.hpp"
#include "apm/server/ws_hub.hpp"
#include "apm/server/ws_send_queue.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"
#include "ws_client.hpp"

namespace apm::server {
namespace {

using test::request;
using test::WsClient;
using Clock = std::chrono::steady_clock;

// Episodes whose snapshots carry `pad_bytes` of padding, so a few hundred steps outgrow the
// kernel's socket buffers.
struct PaddedEpisodeHandle final : EpisodeHandle {
  PaddedEpisodeHandle(int steps, int ms_per_step, std::size_t pad)
      : steps_to_end(steps), step_ms(ms_per_step), pad_bytes(pad) {}
  bool step() override {
    if (finished()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
    ++taken;
    return true;
  }
  void stop() override { halted = true; }
  bool finished() const override { return halted || taken >= steps_to_end; }
  bool stoppedByUser() const override { return halted.load(); }
  nlohmann::json result() const override { return {{"steps", taken.load()}}; }
  nlohmann::json lastSnapshot() const override {
    return {{"step", taken - 1}, {"pad", std::string(pad_bytes, 'x')}};
  }
  int steps_to_end;
  int step_ms;
  std::size_t pad_bytes;
  std::atomic<int> taken{0};
  std::atomic<bool> halted{false};
};

struct PaddedEpisodeBackend final : EpisodeBackend {
  int steps = 400;
  int step_ms = 1;
  std::size_t pad_bytes = 32 * 1024;
  std::vector<std::string> policies() const override { return {"actpermoma"}; }
  std::unique_ptr<EpisodeHandle> open(const EpisodeRequest&) const override {
    return std::make_unique<PaddedEpisodeHandle>(steps, step_ms, pad_bytes);
  }
};

ServerConfig testConfig(const std::string& token = {}) {
  ServerConfig c;
  c.port = 0;
  c.token = token;
  return c;
}

// A server whose episode manager tells the hub of every change.
struct WsServer {
  explicit WsServer(int steps = 3, int step_ms = 1, WsHubConfig hub_config = {},
                    ServerConfig config = testConfig())
      : hub(std::make_shared<WsHub>(hub_config)),
        context(test::testContext(10000, steps, step_ms, listenedBy(hub))),
        http(std::move(config), makeApiRouter(context), hub) {
    http.start();
  }
  WsServer(std::shared_ptr<const EpisodeBackend> backend, WsHubConfig hub_config)
      : hub(std::make_shared<WsHub>(hub_config)),
        context(contextWith(std::move(backend), hub)),
        http(testConfig(), makeApiRouter(context), hub) {
    http.start();
  }
  static ApiContext contextWith(std::shared_ptr<const EpisodeBackend> backend,
                                std::shared_ptr<WsHub> listener) {
    ApiContext c = test::testContext();
    c.episodes =
        std::make_shared<EpisodeManager>(std::move(backend), listenedBy(std::move(listener)));
    return c;
  }
  static EpisodeManagerConfig listenedBy(std::shared_ptr<WsHub> listener) {
    EpisodeManagerConfig c;
    c.listeners.push_back(std::move(listener));
    return c;
  }
  std::string create(bool manual = false) {
    const auto r = request(http.port(), "POST", "/api/episodes",
                           manual ? R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})"
                                  : R"({"scene": {"kind": "simple", "seed": 1}})");
    return nlohmann::json::parse(r.body).at("id").get<std::string>();
  }
  std::string status(const std::string& id) {
    return nlohmann::json::parse(request(http.port(), "GET", "/api/episodes/" + id).body)
        .at("status")
        .get<std::string>();
  }
  // Creates an automatic episode and returns how long it took to finish (polled over REST).
  Clock::duration runToEnd() {
    const auto start = Clock::now();
    const std::string id = create();
    while (status(id) != "finished" && Clock::now() - start < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return Clock::now() - start;
  }
  std::shared_ptr<WsHub> hub;
  ApiContext context;
  HttpServer http;
};

nlohmann::json subscribe(WsClient& client, const std::string& topic) {
  client.send({{"op", "subscribe"}, {"topic", topic}});
  return client.readJson();
}

TEST(WebSocket, OneEpisodesStepsArriveInOrderThenItsEnd) {
  WsServer s(/*steps=*/20);
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected()) << client.upgradeStatus();
  // The first episode's id is known in advance, so nothing is missed.
  EXPECT_EQ(subscribe(client, "episode:episode-1"),
            (nlohmann::json{{"type", "subscribed"}, {"topic", "episode:episode-1"}}));
  ASSERT_EQ(s.create(), "episode-1");
  const auto created = client.readJson();
  EXPECT_EQ(created["type"], "episode");
  EXPECT_EQ(created["event"], "created");
  EXPECT_EQ(created["episode"], "episode-1");
  for (int i = 0; i < 20; ++i) {
    const auto step = client.readJson();
    ASSERT_EQ(step["type"], "step") << step.dump();
    EXPECT_EQ(step["episode"], "episode-1");
    EXPECT_EQ(step["index"], i);
    EXPECT_EQ(step["snapshot"]["step"], i);
  }
  const auto ended = client.readJson();
  EXPECT_EQ(ended["type"], "episode");
  EXPECT_EQ(ended["event"], "ended");
  EXPECT_EQ(ended["view"]["status"], "finished");
  EXPECT_EQ(ended["view"]["steps"], 20);
}

TEST(WebSocket, TheEpisodesTopicSeesEveryEpisodeOnce) {
  WsServer s(/*steps=*/3);
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  EXPECT_EQ(subscribe(client, "episodes")["type"], "subscribed");
  EXPECT_EQ(subscribe(client, "episode:episode-2")["type"], "subscribed");  // no duplicates
  for (int i = 0; i < 3; ++i) s.create();
  std::map<std::string, std::map<std::string, int>> seen;  // episode -> message kind -> count
  int ended = 0;
  while (ended < 3) {
    const auto m = client.readJson();
    ASSERT_FALSE(m.is_null()) << "the stream ended early";
    const std::string kind = m["type"] == "step" ? "step" : m["event"].get<std::string>();
    ++seen[m["episode"].get<std::string>()][kind];
    ended += kind == "ended" ? 1 : 0;
  }
  ASSERT_EQ(seen.size(), 3U);
  for (const auto& [id, kinds] : seen)
    EXPECT_EQ(kinds, (std::map<std::string, int>{{"created", 1}, {"step", 3}, {"ended", 1}})) << id;
}

TEST(WebSocket, UnsubscribeStopsTheTopic) {
  WsServer s;
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  const std::string id = s.create(/*manual=*/true);
  EXPECT_EQ(subscribe(client, "episode:" + id)["type"], "subscribed");
  ASSERT_EQ(request(s.http.port(), "POST", "/api/episodes/" + id + "/step").status, 200);
  EXPECT_EQ(client.readJson()["index"], 0);
  client.send({{"op", "unsubscribe"}, {"topic", "episode:" + id}});
  EXPECT_EQ(client.readJson(),
            (nlohmann::json{{"type", "unsubscribed"}, {"topic", "episode:" + id}}));
  // The step's message would be queued before the step's response: the pong comes first.
  ASSERT_EQ(request(s.http.port(), "POST", "/api/episodes/" + id + "/step").status, 200);
  client.send({{"op", "ping"}});
  EXPECT_EQ(client.readJson(), (nlohmann::json{{"type", "pong"}}));
  client.send({{"op", "unsubscribe"}, {"topic", "episode:" + id}});
  const auto again = client.readJson();
  EXPECT_EQ(again["type"], "error");
  EXPECT_EQ(again["field"], "topic");
  EXPECT_EQ(s.hub->stats().subscriptions, 0U);
}

TEST(WebSocket, BadMessagesAreErrorsAndTheSessionGoesOn) {
  WsHubConfig limits;
  limits.max_subscriptions = 2;
  WsServer s(3, 1, limits);
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  struct Case {
    std::string text;
    std::string field;  // empty: no field named
  };
  for (const Case& c : {Case{"{not json", ""}, Case{"[1, 2]", ""},
                        Case{R"({"topic": "episodes"})", "op"}, Case{R"({"op": 7})", "op"},
                        Case{R"({"op": "dance"})", "op"}, Case{R"({"op": "subscribe"})", "topic"},
                        Case{R"({"op": "subscribe", "topic": 5})", "topic"},
                        Case{R"({"op": "subscribe", "topic": "weather"})", "topic"},
                        Case{R"({"op": "subscribe", "topic": "episode:"})", "topic"},
                        Case{R"({"op": "subscribe", "topic": "episode:a/b"})", "topic"},
                        Case{R"({"op": "subscribe", "topic": "sweep:"})", "topic"}}) {
    client.sendText(c.text);
    const auto reply = client.readJson();
    EXPECT_EQ(reply["type"], "error") << c.text;
    EXPECT_TRUE(reply["message"].is_string()) << c.text;
    if (c.field.empty())
      EXPECT_FALSE(reply.contains("field")) << c.text;
    else
      EXPECT_EQ(reply["field"], c.field) << c.text;
  }
  client.sendBinary("\x01\x02");
  EXPECT_EQ(client.readJson()["type"], "error");
  // Past the cap on subscriptions.
  EXPECT_EQ(subscribe(client, "episodes")["type"], "subscribed");
  EXPECT_EQ(subscribe(client, "sweep:s-1")["type"], "subscribed");
  const auto third = subscribe(client, "sweep:s-2");
  EXPECT_EQ(third["type"], "error");
  EXPECT_EQ(third["field"], "topic");
  EXPECT_EQ(subscribe(client, "episodes")["type"], "subscribed");  // again: not a new one
  client.send({{"op", "ping"}});
  EXPECT_EQ(client.readJson()["type"], "pong");
  EXPECT_EQ(s.hub->stats().subscriptions, 2U);
}

TEST(WebSocket, AnOversizedClientMessageClosesWithTooBig) {
  WsHubConfig limits;
  limits.max_incoming_message_bytes = 1024;
  WsServer s(3, 1, limits);
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  client.sendText(R"({"op": "ping", "pad": ")" + std::string(2000, 'x') + "\"}");
  const auto r = client.read();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(client.closeCode(), 1009);
  WsClient other(s.http.port());  // the server goes on
  ASSERT_TRUE(other.connected());
  other.send({{"op", "ping"}});
  EXPECT_EQ(other.readJson()["type"], "pong");
}

TEST(WebSocket, WithATokenTheUpgradeNeedsIt) {
  WsServer s(3, 1, {}, testConfig("s3cret"));
  EXPECT_EQ(WsClient(s.http.port()).upgradeStatus(), 401);
  EXPECT_EQ(WsClient(s.http.port(), "/ws", {{"Authorization", "Bearer nope"}}).upgradeStatus(),
            401);
  EXPECT_EQ(WsClient(s.http.port(), "/ws?access_token=nope").upgradeStatus(), 401);
  EXPECT_EQ(WsClient(s.http.port(), "/ws?access_token=%zz").upgradeStatus(), 400);
  WsClient with_header(s.http.port(), "/ws", {{"Authorization", "Bearer s3cret"}});
  EXPECT_EQ(with_header.upgradeStatus(), 101);
  WsClient with_query(s.http.port(), "/ws?access_token=s3cret");
  EXPECT_EQ(with_query.upgradeStatus(), 101);
  with_query.send({{"op", "ping"}});
  EXPECT_EQ(with_query.readJson()["type"], "pong");
}

TEST(WebSocket, WithoutAHubTheEndpointIs404) {
  HttpServer http(testConfig(), makeApiRouter(test::testContext()));
  http.start();
  EXPECT_EQ(WsClient(http.port()).upgradeStatus(), 404);
  EXPECT_EQ(request(http.port(), "GET", "/ws").status, 404);
  WsServer s;
  EXPECT_EQ(WsClient(s.http.port(), "/elsewhere").upgradeStatus(), 404);
  EXPECT_EQ(request(s.http.port(), "GET", "/ws").status, 426);  // not an upgrade
  EXPECT_EQ(request(s.http.port(), "GET", "/api/health").status, 200);
}

TEST(WebSocket, WebSocketsHaveTheirOwnCapsInAllAndPerOrigin) {
  ServerConfig config = testConfig();
  config.max_http_connections = 2;
  config.max_websockets = 3;
  config.max_websockets_per_origin = 2;
  WsServer s(3, 1, {}, config);
  const std::string own = "http://127.0.0.1:" + std::to_string(s.http.port());
  WsClient a(s.http.port(), "/ws", {{"Origin", own}});
  WsClient b(s.http.port(), "/ws", {{"Origin", own}});
  ASSERT_TRUE(a.connected());
  ASSERT_TRUE(b.connected());
  EXPECT_EQ(s.http.openWebSockets(), 2);
  EXPECT_EQ(WsClient(s.http.port(), "/ws", {{"Origin", own}}).upgradeStatus(), 503);  // per Origin
  WsClient c(s.http.port());  // no Origin: another key
  ASSERT_TRUE(c.connected());
  EXPECT_EQ(WsClient(s.http.port()).upgradeStatus(), 503);  // in all
  // An upgrade hands its HTTP slot back: HTTP is served as before.
  for (int i = 0; i < 200 && s.http.openHttpConnections() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(s.http.openHttpConnections(), 0);
  EXPECT_EQ(request(s.http.port(), "GET", "/api/health").status, 200);
}

TEST(WebSocket, PublishReachesTheSweepsSubscribers) {
  WsServer s;
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  EXPECT_EQ(subscribe(client, "sweep:sweep-7")["type"], "subscribed");
  const auto text = std::make_shared<const std::string>(R"({"type":"sweep","done":3,"total":10})");
  EXPECT_EQ(s.hub->publish("sweep:sweep-8", text), 0U);
  EXPECT_EQ(s.hub->publish("sweep:sweep-7", text), 1U);
  const auto r = client.read();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.binary);
  EXPECT_EQ(r.data, *text);
}

TEST(WebSocket, BinaryFramesArriveAsBinary) {
  WsServer s;
  WsClient client(s.http.port());
  ASSERT_TRUE(client.connected());
  EXPECT_EQ(subscribe(client, "episode:episode-9")["type"], "subscribed");
  const std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const nlohmann::json header{{"type", "render"}, {"episode", "episode-9"}, {"view", "tsdf"}};
  const auto frame = makeBinaryFrame(header, png);
  EXPECT_EQ(s.hub->publishBinary("episode:episode-9", frame), 1U);
  const auto r = client.read();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.binary);
  EXPECT_EQ(r.data, *frame);
  const auto parsed = parseBinaryFrame(r.data);
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->header, header);
  EXPECT_EQ(parsed->payload, png);
}

TEST(WebSocket, AClientThatStopsReadingSlowsNoEpisodeAndIsToldWhatItLost) {
  auto backend = std::make_shared<PaddedEpisodeBackend>();  // 400 steps of 32 KiB: 12.8 MB
  WsHubConfig limits;
  limits.queue.max_bytes = 256 * 1024;
  WsServer s(backend, limits);
  const auto alone = s.runToEnd();  // episode-1, nobody listening

  WsClient idle(s.http.port(), "/ws", {}, /*receive_buffer_bytes=*/4096);
  ASSERT_TRUE(idle.connected());
  EXPECT_EQ(subscribe(idle, "episode:episode-2")["type"], "subscribed");
  const auto watched = s.runToEnd();  // episode-2, its subscriber reads nothing meanwhile
  EXPECT_LT(watched, 3 * alone) << "alone " << std::chrono::duration<double>(alone).count()
                                << " s, watched " << std::chrono::duration<double>(watched).count()
                                << " s";
  const WsHubStats stats = s.hub->stats();
  EXPECT_LE(stats.peak_queued_bytes, limits.queue.max_bytes);
  EXPECT_GT(stats.peak_queued_bytes, 0U);
  EXPECT_GT(stats.dropped, 0U);

  // Reading at last: what is left, in order, told how much was lost, and the end.
  std::uint64_t dropped = 0;
  int steps = 0;
  int last_index = -1;
  for (;;) {
    const auto m = idle.readJson();
    ASSERT_FALSE(m.is_null()) << "no end after " << steps << " steps";
    if (m["type"] == "dropped") dropped += m["count"].get<std::uint64_t>();
    if (m["type"] == "step") {
      EXPECT_GT(m["index"].get<int>(), last_index);
      last_index = m["index"].get<int>();
      ++steps;
    }
    if (m["type"] == "episode" && m["event"] == "ended") break;
  }
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(dropped + static_cast<std::uint64_t>(steps), 400U);  // only steps were dropped
  EXPECT_EQ(last_index, 399);  // latest wins: the newest step is never lost
}

TEST(WebSocket, AClientThatTakesNothingWhileItsQueueOverflowsIsDisconnected) {
  auto backend = std::make_shared<PaddedEpisodeBackend>();  // 400 steps of 32 KiB
  WsHubConfig limits;
  limits.queue.max_bytes = 256 * 1024;
  limits.stall_timeout_ms = 300;
  WsServer s(backend, limits);
  WsClient idle(s.http.port(), "/ws", {}, /*receive_buffer_bytes=*/4096);
  WsClient reader(s.http.port());
  ASSERT_TRUE(idle.connected());
  ASSERT_TRUE(reader.connected());
  EXPECT_EQ(subscribe(idle, "episode:episode-1")["type"], "subscribed");
  (void)s.runToEnd();  // the idle one reads nothing meanwhile
  for (int i = 0; i < 200 && s.hub->stats().stalled_closed == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(s.hub->stats().stalled_closed, 1U);
  EXPECT_EQ(s.hub->stats().sessions, 1U);  // the reader
  for (int i = 0; i < 200 && s.http.openWebSockets() > 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(s.http.openWebSockets(), 1);  // its slot is free again
  reader.send({{"op", "ping"}});
  EXPECT_EQ(reader.readJson()["type"], "pong");
}

TEST(WebSocket, StopClosesTheWebSocketsAndReturnsPromptly) {
  WsHubConfig limits;
  limits.close_grace_ms = 250;
  auto s = std::make_unique<WsServer>(3, 1, limits);
  WsClient reading(s->http.port());
  WsClient silent(s->http.port());
  ASSERT_TRUE(reading.connected());
  ASSERT_TRUE(silent.connected());
  EXPECT_EQ(subscribe(silent, "episodes")["type"], "subscribed");
  std::atomic<int> close_code{-1};
  std::thread reader([&] {
    while (reading.read(std::chrono::seconds(20)).ok) {
    }
    close_code = reading.closeCode();
  });
  const auto start = Clock::now();
  s->http.stop();
  const auto took = Clock::now() - start;
  reader.join();
  EXPECT_EQ(close_code.load(), 1001);  // going away
  // Well under the 30 s a close handshake may take: the silent client did not hold it up.
  EXPECT_LT(took, std::chrono::seconds(10));
  s.reset();
}

// --- the parts on their own ----------------------------------------------------------------

WsMessage message(const std::string& text, bool droppable) {
  return {std::make_shared<const std::string>(text), false, droppable};
}

TEST(WsSendQueue, KeepsOrderAndRestartsTheWriterWhenIdle) {
  WsSendQueue q({8, 1024});
  EXPECT_TRUE(q.push(message("a", true)));  // idle: start the writer
  EXPECT_FALSE(q.push(message("b", false)));
  EXPECT_EQ(*q.pop()->payload, "a");
  EXPECT_EQ(*q.pop()->payload, "b");
  EXPECT_FALSE(q.pop().has_value());
  EXPECT_TRUE(q.push(message("c", true)));
}

TEST(WsSendQueue, WhenFullTheOldestStepsGoFirstAndTheLossIsReported) {
  WsSendQueue q({3, 1024});
  q.push(message("step0", true));
  q.push(message("ended", false));
  q.push(message("step1", true));
  q.push(message("step2", true));  // drops step0
  q.push(message("step3", true));  // drops step1
  EXPECT_EQ(q.stats().queued_messages, 3U);
  EXPECT_EQ(q.stats().dropped, 2U);
  EXPECT_EQ(*q.pop()->payload, R"({"type":"dropped","count":2})");
  EXPECT_EQ(*q.pop()->payload, "ended");
  EXPECT_EQ(*q.pop()->payload, "step2");
  EXPECT_EQ(*q.pop()->payload, "step3");
  EXPECT_FALSE(q.pop().has_value());
}

TEST(WsSendQueue, KeptMessagesOutrankANewStepButNotEachOther) {
  WsSendQueue q({2, 1024});
  q.push(message("created", false));
  q.push(message("ended", false));
  q.push(message("step", true));  // nothing droppable waits: the step itself goes
  EXPECT_EQ(q.stats().dropped, 1U);
  q.push(message("removed", false));  // the oldest kept one makes room
  EXPECT_EQ(*q.pop()->payload, R"({"type":"dropped","count":2})");
  EXPECT_EQ(*q.pop()->payload, "ended");
  EXPECT_EQ(*q.pop()->payload, "removed");
}

TEST(WsSendQueue, AnOverflowRaisesOneAlarmUntilTheWriterTakesAMessage) {
  WsSendQueue q({2, 1024});
  q.push(message("a", true));
  EXPECT_FALSE(q.overflowAlarm().has_value());  // nothing dropped yet
  q.pop();  // the writer takes "a" (its write in flight)
  q.push(message("b", true));
  q.push(message("c", true));
  q.push(message("d", true));  // drops "b"
  const auto alarm = q.overflowAlarm();
  ASSERT_TRUE(alarm.has_value());
  EXPECT_EQ(*alarm, 1U);  // one message taken when it began
  EXPECT_FALSE(q.overflowAlarm().has_value());  // once per overflow
  q.push(message("e", true));
  EXPECT_FALSE(q.overflowAlarm().has_value());
  EXPECT_EQ(q.taken(), 1U);
  q.pop();  // the client read: the writer goes on
  EXPECT_GT(q.taken(), *alarm);
  q.push(message("f", true));
  q.push(message("g", true));  // overflows again: a new alarm
  EXPECT_TRUE(q.overflowAlarm().has_value());
}

TEST(WsSendQueue, BytesStayUnderTheCapAndABigMessageGoesAlone) {
  WsSendQueue q({100, 1024});
  for (int i = 0; i < 50; ++i) q.push(message(std::string(100, 'x'), true));
  EXPECT_LE(q.stats().peak_queued_bytes, 1024U);
  EXPECT_EQ(q.stats().queued_bytes, 1000U);
  while (q.pop()) {
  }
  q.push(message(std::string(5000, 'y'), true));
  EXPECT_EQ(q.stats().queued_messages, 1U);
  EXPECT_EQ(q.pop()->payload->size(), 5000U);
}

TEST(WsFrame, HeaderLengthIsLittleEndianThenHeaderThenPayload) {
  const std::string payload("\0\1\2", 3);
  const auto frame = makeBinaryFrame({{"k", 1}}, payload);
  ASSERT_EQ(frame->size(), 4U + 7U + 3U);  // {"k":1}
  EXPECT_EQ(frame->substr(0, 4), std::string("\x07\0\0\0", 4));
  EXPECT_EQ(frame->substr(4, 7), R"({"k":1})");
  EXPECT_EQ(frame->substr(11), payload);
  EXPECT_FALSE(parseBinaryFrame("\x07\0").has_value());
  EXPECT_FALSE(parseBinaryFrame(std::string("\x09\0\0\0{\"k\":1}", 11)).has_value());
  EXPECT_THROW((void)makeBinaryFrame(nlohmann::json::array(), payload), std::invalid_argument);
}

TEST(WsHub, TopicsAndTheirForms) {
  EXPECT_EQ(WsHub::topicError("episodes"), "");
  EXPECT_EQ(WsHub::topicError("episode:episode-12"), "");
  EXPECT_EQ(WsHub::topicError("sweep:sweep-3"), "");
  for (const char* bad : {"", "episode", "episode:", "sweeps", "sweep:", "episode:a b", "x:y"})
    EXPECT_NE(WsHub::topicError(bad), "") << bad;
  EXPECT_NE(WsHub::topicError("episode:" + std::string(129, 'a')), "");
  WsHubConfig bad;
  bad.queue.max_messages = 0;
  EXPECT_THROW(WsHub{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace apm::server
