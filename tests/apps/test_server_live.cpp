// The real server over the internal simulator, watched live: a WebSocket client subscribed to
// every episode receives each step of an episode it starts over REST, in order, equal to the
// stored steps, then the episode's end with the record GET returns.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "../experiments/temp_dir.hpp"
#include "../server/http_client.hpp"
#include "../server/ws_client.hpp"
#include "apm/server/ws_frame.hpp"
#include "server_process.hpp"

namespace apm::app {
namespace {

TEST(ServerLive, AWebSocketClientReceivesEveryStepOfARestEpisodeInOrder) {
  apm::test::TempDir dir;
  test::ServerProcess server({"--port", "0", "--threads", "1", "--db", (dir / "s.sqlite").string(),
                              "--reachability", test::smallMapPath()});
  ASSERT_NE(server.port(), 0);
  server::test::WsClient ws(server.port());
  ASSERT_TRUE(ws.connected()) << ws.upgradeStatus();
  ws.send({{"op", "subscribe"}, {"topic", "episodes"}});
  ASSERT_EQ(ws.read().json()["type"], "subscribed");

  server::test::ClientResponse created;
  for (int i = 0; i < 600; ++i) {
    created = server::test::request(server.port(), "POST", "/api/episodes",
                                    R"({"scene": {"kind": "complex", "seed": 7}, "policy": "actpermoma"})");
    if (created.status != 503) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string id = nlohmann::json::parse(created.body)["id"];
  // Its overview as frames too, from whichever step it has reached.
  ws.send({{"op", "subscribe"}, {"topic", "render:" + id + ":overview:160x120"}});

  std::vector<nlohmann::json> snapshots;
  nlohmann::json ended;
  int frames = 0;
  for (int guard = 0; guard < 1000 && ended.is_null(); ++guard) {
    const auto m = ws.read(std::chrono::seconds(60));
    ASSERT_TRUE(m.ok) << m.error;
    if (m.binary) {
      const auto frame = server::parseBinaryFrame(m.data);
      ASSERT_TRUE(frame);
      EXPECT_EQ(frame->header["view"], "overview");
      EXPECT_EQ(frame->payload.substr(1, 3), "PNG");
      ++frames;
      continue;
    }
    const nlohmann::json j = m.json();
    ASSERT_NE(j["type"], "dropped") << "a reading client lost messages";
    if (j["type"] == "step") {
      EXPECT_EQ(j["episode"], id);
      EXPECT_EQ(j["index"], snapshots.size());
      snapshots.push_back(j["snapshot"]);
    } else if (j["type"] == "episode" && j["event"] == "ended") {
      ended = j["view"];
    }
  }
  ASSERT_FALSE(ended.is_null());
  // Frames are drawn off the planner's thread and may trail the episode's end; read what comes.
  for (int i = 0; i < 40 && frames == 0; ++i) {
    const auto m = ws.read(std::chrono::seconds(5));
    if (m.ok && m.binary) ++frames;
  }
  EXPECT_GT(frames, 0);
  const auto stored = nlohmann::json::parse(
      server::test::request(server.port(), "GET", "/api/episodes/" + id + "/steps").body);
  ASSERT_GT(snapshots.size(), 1U);
  EXPECT_EQ(nlohmann::json(snapshots), stored);
  const auto view = nlohmann::json::parse(server::test::request(server.port(), "GET", "/api/episodes/" + id).body);
  EXPECT_EQ(ended["status"], view["status"]);
  EXPECT_EQ(ended["result"], view["result"]);
  EXPECT_EQ(ended["steps"], snapshots.size());
  EXPECT_EQ(WEXITSTATUS(server.signalAndWait(SIGTERM)), 0);
}

}  // namespace
}  // namespace apm::app
