// The real server's answers against the schemas the web UI's types come from: every text message
// a WebSocket client receives while episodes of several policies run, one is stepped by hand and
// stopped and a sweep runs (schema/ws_messages.schema.json); GET /api/episodes/{id} of finished,
// stopped, paused, running and (after the server was killed) failed episodes and every entry of
// GET /api/episodes (episode_view.schema.json); every stored step (step_snapshot.schema.json).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "../experiments/temp_dir.hpp"
#include "../server/http_client.hpp"
#include "../server/ws_client.hpp"
#include "../support/json_schema_check.hpp"
#include "server_process.hpp"

namespace apm::app {
namespace {

using Json = nlohmann::json;

std::vector<std::string> args(const apm::test::TempDir& dir) {
  return {"--port", "0", "--threads", "2", "--sweep-threads", "1", "--db", (dir / "s.sqlite").string(),
          "--reachability", test::smallMapPath()};
}

Json get(std::uint16_t port, const std::string& target) {
  const auto r = server::test::request(port, "GET", target);
  EXPECT_EQ(r.status, 200) << target << ": " << r.body;
  return Json::parse(r.body);
}

// POST, retried while the server is still loading its map (503).
Json post(std::uint16_t port, const std::string& target, const std::string& body) {
  server::test::ClientResponse r;
  for (int i = 0; i < 600; ++i) {
    r = server::test::request(port, "POST", target, body);
    if (r.status != 503) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(r.status == 200 || r.status == 201) << target << ": " << r.status << " " << r.body;
  return Json::parse(r.body);
}

void expectValid(const Json& value, const std::string& schema, const std::string& what) {
  const auto errors = apm::test::projectSchemas().errors(value, schema);
  EXPECT_TRUE(errors.empty()) << what << " against " << schema << ":\n" << apm::test::joined(errors);
}

// A GET /api/episodes/{id} answer: valid, with its last snapshot; returns its status.
std::string checkEpisode(std::uint16_t port, const std::string& id) {
  const Json view = get(port, "/api/episodes/" + id);
  expectValid(view, "episode_view.schema.json", "GET /api/episodes/" + id);
  EXPECT_TRUE(view.contains("last_snapshot")) << id;
  return view.value("status", "");
}

struct Listener {
  explicit Listener(std::uint16_t port) : ws(port) {}
  // Reads text messages, validating each, until `done` holds for one (or the time runs out).
  bool readUntil(const std::function<bool(const Json&)>& done, std::chrono::seconds limit = std::chrono::seconds(120)) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      const auto m = ws.read(std::chrono::seconds(30));
      if (!m.ok) return false;
      if (m.binary) continue;
      const Json j = m.json();
      expectValid(j, "ws_messages.schema.json", "message " + m.data.substr(0, 80));
      ++types[j.value("type", "?") + (j.contains("event") ? ":" + j["event"].get<std::string>() : "")];
      if (done(j)) return true;
    }
    return false;
  }
  server::test::WsClient ws;
  std::map<std::string, int> types;
};

TEST(ServerSchema, RealAnswersAndMessagesValidate) {
  apm::test::TempDir dir;
  std::set<std::string> statuses;
  std::string failed_id;
  {
    test::ServerProcess server(args(dir));
    ASSERT_NE(server.port(), 0);
    const std::uint16_t port = server.port();
    Listener l(port);
    ASSERT_TRUE(l.ws.connected()) << l.ws.upgradeStatus();
    for (const char* topic : {"episodes", "sweep:sweep-1"}) l.ws.send({{"op", "subscribe"}, {"topic", topic}});
    l.ws.send({{"op", "ping"}});
    l.ws.send({{"op", "hover"}});  // an error message: unknown op
    ASSERT_TRUE(l.readUntil([](const Json& j) { return j["type"] == "error"; }));

    // Two that run on their own, one stepped by hand and stopped, one left paused.
    std::vector<std::string> ran;
    for (const char* body : {R"({"scene": {"kind": "complex", "seed": 7}, "policy": "actpermoma"})",
                             R"({"scene": {"kind": "simple", "seed": 2}, "policy": "naive", "criterion": "physical"})"}) {
      ran.push_back(post(port, "/api/episodes", body)["id"]);
      statuses.insert(checkEpisode(port, ran.back()));  // queued or running, most likely
    }
    // This one names its target (the scene's own box), which its view's labels then carry.
    const Json scene4 = post(port, "/api/scenes", R"({"kind": "simple", "seed": 4})");
    const Json targeted{{"scene_id", scene4["id"]}, {"policy", "random"}, {"manual", true},
                        {"target", scene4["scene"]["target_rough_box"]}};
    const std::string stopped = post(port, "/api/episodes", targeted.dump())["id"];
    failed_id = post(port, "/api/episodes",
                     R"({"scene": {"kind": "complex", "seed": 5}, "policy": "breyer", "manual": true})")["id"];
    for (int i = 0; i < 2; ++i) (void)post(port, "/api/episodes/" + stopped + "/step", "");
    (void)post(port, "/api/episodes/" + failed_id + "/step", "");
    statuses.insert(checkEpisode(port, stopped));    // paused
    EXPECT_EQ(get(port, "/api/episodes/" + stopped)["labels"]["target"], targeted["target"]);
    (void)post(port, "/api/episodes/" + stopped + "/stop", "");
    std::size_t ended = 0;
    ASSERT_TRUE(l.readUntil([&](const Json& j) { return j["type"] == "episode" && j["event"] == "ended" && ++ended == 3; }));
    for (const std::string& id : ran) statuses.insert(checkEpisode(port, id));
    statuses.insert(checkEpisode(port, stopped));

    const Json sweep = post(port, "/api/sweeps", R"({"policies": ["naive"], "scene_kinds": ["simple"], "episodes": 2})");
    ASSERT_EQ(sweep["id"], "sweep-1");
    ASSERT_TRUE(l.readUntil([](const Json& j) {
      return j["type"] == "sweep" && j["view"]["status"] != "queued" && j["view"]["status"] != "running";
    }));
    l.ws.send({{"op", "unsubscribe"}, {"topic", "episodes"}});
    ASSERT_TRUE(l.readUntil([](const Json& j) { return j["type"] == "unsubscribed"; }));

    const Json list = get(port, "/api/episodes?limit=100");
    ASSERT_GE(list["episodes"].size(), 4u);
    for (const Json& entry : list["episodes"]) expectValid(entry, "episode_view.schema.json", "a list entry");
    std::size_t steps = 0;
    for (const Json& entry : list["episodes"]) {
      const Json stored = get(port, "/api/episodes/" + entry["id"].get<std::string>() + "/steps");
      for (const Json& s : stored) expectValid(s, "step_snapshot.schema.json", "a stored step");
      steps += stored.size();
    }
    for (const char* type : {"subscribed", "pong", "error", "step", "episode:created", "episode:ended", "sweep",
                             "unsubscribed"})
      EXPECT_GE(l.types[type], 1) << type;
    std::printf("messages:");
    for (const auto& [type, n] : l.types) std::printf(" %s %d", type.c_str(), n);
    std::printf("; %zu stored steps\n", steps);
    server.signalAndWait(SIGKILL);  // the paused episode is cut short
  }
  test::ServerProcess again(args(dir));
  ASSERT_NE(again.port(), 0);
  statuses.insert(checkEpisode(again.port(), failed_id));
  for (const char* status : {"finished", "stopped", "paused", "error"}) EXPECT_TRUE(statuses.count(status)) << status;
  EXPECT_EQ(WEXITSTATUS(again.signalAndWait(SIGTERM)), 0);
}

}  // namespace
}  // namespace apm::app
