// The real server over the internal simulator, killed with SIGKILL mid-work and started again on
// the same database: every finished episode is there with its steps, the episode it was running
// ends as an error, and the sweep it was running resumes, skipping what it had stored.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "../experiments/temp_dir.hpp"
#include "../server/http_client.hpp"
#include "server_process.hpp"

namespace apm::app {
namespace {

using server::test::request;

struct Client {
  std::uint16_t port;
  nlohmann::json get(const std::string& target) const {
    const auto r = request(port, "GET", target);
    return r.status == 200 ? nlohmann::json::parse(r.body) : nlohmann::json{{"http_status", r.status}};
  }
  server::test::ClientResponse post(const std::string& target, const std::string& body) const {
    return request(port, "POST", target, body);
  }
  // POST, retried while the server is still loading the reachability map (503).
  nlohmann::json create(const std::string& target, const std::string& body) const {
    for (int i = 0; i < 600; ++i) {
      const auto r = post(target, body);
      if (r.status == 201) return nlohmann::json::parse(r.body);
      if (r.status != 503) return {{"http_status", r.status}, {"body", r.body}};
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return {{"http_status", 503}};
  }
  template <class Done>
  nlohmann::json waitUntil(const std::string& target, Done done) const {
    nlohmann::json v;
    for (int i = 0; i < 1200; ++i) {
      v = get(target);
      if (done(v)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return v;
  }
};

TEST(ServerRestart, NothingFinishedIsLostToAKillAndTheSweepResumes) {
  apm::test::TempDir dir;
  const std::vector<std::string> args{"--port", "0", "--threads", "1", "--sweep-threads", "1",
                                      "--db", (dir / "server.sqlite").string(),
                                      "--reachability", test::smallMapPath()};
  std::string finished_id, manual_id, sweep_id;
  nlohmann::json finished, finished_steps;
  std::size_t stored_before_kill = 0;
  {
    test::ServerProcess server(args);
    ASSERT_NE(server.port(), 0);
    const Client c{server.port()};
    const auto scene = c.create("/api/scenes", R"({"kind": "simple", "seed": 7})");
    ASSERT_TRUE(scene.contains("id")) << scene.dump();
    const auto e = c.create("/api/episodes", R"({"scene": {"kind": "simple", "seed": 7}, "policy": "naive"})");
    ASSERT_TRUE(e.contains("id")) << e.dump();
    finished_id = e["id"];
    finished = c.waitUntil("/api/episodes/" + finished_id, [](const nlohmann::json& v) {
      return v.value("status", "") == "finished";
    });
    ASSERT_EQ(finished["status"], "finished") << finished.dump();
    finished_steps = nlohmann::json::parse(request(server.port(), "GET", "/api/episodes/" + finished_id + "/steps").body);
    const auto m = c.create("/api/episodes", R"({"scene_id": ")" + scene["id"].get<std::string>() +
                                                 R"(", "policy": "naive", "manual": true})");
    ASSERT_TRUE(m.contains("id")) << m.dump();
    manual_id = m["id"];
    ASSERT_EQ(c.post("/api/episodes/" + manual_id + "/step", "").status, 200);
    const auto s = c.create("/api/sweeps", R"({"policies": ["naive"], "scene_kinds": ["simple"], "episodes": 8})");
    ASSERT_TRUE(s.contains("id")) << s.dump();
    sweep_id = s["id"];
    const auto progress = c.waitUntil("/api/sweeps/" + sweep_id, [](const nlohmann::json& v) {
      return v.contains("progress") && v["progress"].value("done", 0) >= 2;
    });
    stored_before_kill = progress["progress"]["done"];
    ASSERT_GE(stored_before_kill, 2U) << progress.dump();
    const int status = server.signalAndWait(SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(status));
  }
  test::ServerProcess again(args);
  ASSERT_NE(again.port(), 0);
  const Client c{again.port()};
  nlohmann::json stored = c.get("/api/episodes/" + finished_id);
  EXPECT_EQ(stored["status"], "finished");
  EXPECT_EQ(stored["result"], finished["result"]);
  EXPECT_EQ(nlohmann::json::parse(request(again.port(), "GET", "/api/episodes/" + finished_id + "/steps").body),
            finished_steps);
  const auto manual = c.get("/api/episodes/" + manual_id);
  EXPECT_EQ(manual["status"], "error");
  EXPECT_EQ(manual["steps"], 1);
  EXPECT_EQ(c.post("/api/episodes/" + manual_id + "/step", "").status, 409);
  const auto sweep = c.waitUntil("/api/sweeps/" + sweep_id, [](const nlohmann::json& v) {
    return v.value("status", "") == "finished";
  });
  ASSERT_EQ(sweep["status"], "finished") << sweep.dump();
  EXPECT_GE(sweep["progress"]["skipped"].get<std::size_t>(), stored_before_kill);
  EXPECT_EQ(sweep["progress"]["completed"], 8);
  const auto results = c.get("/api/sweeps/" + sweep_id + "/results");
  EXPECT_EQ(results["episodes"], 8);
  // Ids go on after the stored ones.
  const auto next = c.create("/api/scenes", R"({"kind": "simple", "seed": 1})");
  EXPECT_EQ(next["id"], "scene-3");  // scene-2 came with the episode given {kind, seed}
  EXPECT_EQ(WEXITSTATUS(again.signalAndWait(SIGTERM)), 0);
}

}  // namespace
}  // namespace apm::app
