// Episodes over REST against a scripted backend: created, run by a worker to the end, stepped by
// hand, stopped (one and all), listed, deleted; every misuse a JSON error.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "apm/server/http_server.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"

namespace apm::server {
namespace {

using test::request;

struct EpisodesServer {
  explicit EpisodesServer(int steps = 3, int step_ms = 1, EpisodeManagerConfig episodes = {})
      : http(config(), makeApiRouter(test::testContext(10000, steps, step_ms, episodes))) {
    http.start();
  }
  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    return c;
  }
  test::ClientResponse post(const std::string& target, const std::string& body = "{}") {
    return request(http.port(), "POST", target, body);
  }
  nlohmann::json get(const std::string& target) {
    return nlohmann::json::parse(request(http.port(), "GET", target).body);
  }
  // Polls until the episode's status is `status` (or 10 s pass).
  nlohmann::json waitFor(const std::string& id, const std::string& status) {
    nlohmann::json e;
    for (int i = 0; i < 2000; ++i) {
      e = get("/api/episodes/" + id);
      if (e["status"] == status) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return e;
  }
  HttpServer http;
};

EpisodeManagerConfig managerConfig(int workers, std::size_t max_active, std::size_t max_kept) {
  EpisodeManagerConfig c;
  c.workers = workers;
  c.max_active = max_active;
  c.max_kept = max_kept;
  return c;
}

std::string idOf(const test::ClientResponse& r) {
  return nlohmann::json::parse(r.body)["id"].get<std::string>();
}

TEST(EpisodesApi, AnAutomaticEpisodeRunsToItsEnd) {
  EpisodesServer s;
  const auto created = s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 4}, "policy": "naive"})");
  ASSERT_EQ(created.status, 201) << created.body;
  const auto e = s.waitFor(idOf(created), "finished");
  EXPECT_EQ(e["status"], "finished");
  EXPECT_EQ(e["steps"], 3);
  EXPECT_EQ(e["result"]["outcome"], "success");
  EXPECT_EQ(e["result"]["policy"], "naive");
  EXPECT_EQ(e["labels"]["scene_kind"], "simple");
  EXPECT_EQ(e["last_snapshot"]["step"], 2);
  EXPECT_EQ(s.get("/api/episodes/" + idOf(created) + "/steps").size(), 3U);
}

TEST(EpisodesApi, AManualEpisodeWaitsForEachStep) {
  EpisodesServer s;
  const auto scene = s.post("/api/scenes", R"({"kind": "complex", "seed": 2})");
  const auto created = s.post("/api/episodes", R"({"scene_id": ")" + idOf(scene) + R"(", "manual": true})");
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string id = idOf(created);
  EXPECT_EQ(s.get("/api/episodes/" + id)["status"], "paused");
  EXPECT_EQ(s.get("/api/episodes/" + id)["steps"], 0);
  for (int i = 1; i <= 3; ++i) {
    const auto stepped = s.post("/api/episodes/" + id + "/step");
    ASSERT_EQ(stepped.status, 200) << stepped.body;
    EXPECT_EQ(nlohmann::json::parse(stepped.body)["steps"], i);
  }
  EXPECT_EQ(s.get("/api/episodes/" + id)["status"], "finished");
  const auto again = s.post("/api/episodes/" + id + "/step");
  EXPECT_EQ(again.status, 409);
}

TEST(EpisodesApi, StopHaltsOneAndStopAllHaltsEvery) {
  EpisodesServer s(/*steps=*/100000, /*step_ms=*/2, managerConfig(/*workers=*/2, 8, 1000));
  const std::string a = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}})"));
  const std::string b = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 2}})"));
  const std::string m = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 3}, "manual": true})"));
  EXPECT_EQ(s.waitFor(a, "running")["status"], "running");
  const auto stopped = s.post("/api/episodes/" + a + "/stop");
  EXPECT_EQ(stopped.status, 200);
  EXPECT_EQ(s.waitFor(a, "stopped")["status"], "stopped");
  EXPECT_EQ(s.post("/api/episodes/" + a + "/stop").status, 409);
  const auto all = s.post("/api/stop");
  EXPECT_EQ(nlohmann::json::parse(all.body)["stopped"], 2);
  EXPECT_EQ(s.waitFor(b, "stopped")["status"], "stopped");
  EXPECT_EQ(s.get("/api/episodes/" + m)["status"], "stopped");
}

TEST(EpisodesApi, TooManyActiveEpisodesIs429) {
  EpisodesServer s(100000, 1, managerConfig(1, 2, 1000));
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})").status, 201);
  const auto r = s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}})");
  EXPECT_EQ(r.status, 429);
  EXPECT_EQ(nlohmann::json::parse(r.body)["error"]["code"], "too_many_episodes");
}

TEST(EpisodesApi, ARefusedEpisodeLeavesNoSceneBehind) {
  ApiContext context = test::testContext(10000, 100000, 1, managerConfig(1, 2, 1000));
  HttpServer http(EpisodesServer::config(), makeApiRouter(context));
  http.start();
  const auto post = [&http](const std::string& body) {
    return request(http.port(), "POST", "/api/episodes", body).status;
  };
  EXPECT_EQ(post(R"({"scene": {"kind": "simple", "seed": 1}, "policy": "telepathy"})"), 422);
  EXPECT_EQ(post(R"({"scene": {"kind": "simple", "seed": 1}, "criterion": "vibes"})"), 422);
  EXPECT_EQ(context.scenes->size(), 0U);  // refused before it was accepted
  for (int i = 0; i < 2; ++i) EXPECT_EQ(post(R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})"), 201);
  EXPECT_EQ(context.scenes->size(), 2U);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(post(R"({"scene": {"kind": "complex", "seed": 2}})"), 429);
  EXPECT_EQ(context.scenes->size(), 2U);  // none for the five refused
}

TEST(EpisodesApi, APausedEpisodeNobodyStepsIsStoppedAfterTheIdleTimeout) {
  EpisodeManagerConfig c = managerConfig(1, 1, 1000);
  c.manual_idle_timeout_ms = 300;
  EpisodesServer s(100, 1, c);
  const std::string stepped = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})"));
  EXPECT_EQ(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 2}})").status, 429);  // its slot
  for (int i = 0; i < 4; ++i) {  // stepped well within the timeout: it stays
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    ASSERT_EQ(s.post("/api/episodes/" + stepped + "/step").status, 200);
  }
  EXPECT_EQ(s.get("/api/episodes/" + stepped)["status"], "paused");
  const auto e = s.waitFor(stepped, "stopped");  // then left alone
  EXPECT_EQ(e["status"], "stopped");
  EXPECT_EQ(e["steps"], 4);
  EXPECT_NE(e.value("stop_reason", "").find("idle"), std::string::npos) << e.dump();
  EXPECT_EQ(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 2}, "manual": true})").status, 201);
}

TEST(EpisodesApi, ListFiltersAndPagesNewestFirst) {
  EpisodesServer s;
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i)
    ids.push_back(idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})")));
  auto page = s.get("/api/episodes?limit=2");
  EXPECT_EQ(page["total"], 3);
  ASSERT_EQ(page["episodes"].size(), 2U);
  EXPECT_EQ(page["episodes"][0]["id"], ids[2]);
  page = s.get("/api/episodes?offset=2&limit=2");
  ASSERT_EQ(page["episodes"].size(), 1U);
  EXPECT_EQ(page["episodes"][0]["id"], ids[0]);
  EXPECT_EQ(s.get("/api/episodes?status=finished")["total"], 0);
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes?limit=x").status, 400);
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes?limit=100000").status, 422);
}

TEST(EpisodesApi, DeleteForgetsOnlyEndedEpisodes) {
  EpisodesServer s;
  const std::string id = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})"));
  EXPECT_EQ(request(s.http.port(), "DELETE", "/api/episodes/" + id).status, 409);
  EXPECT_EQ(s.post("/api/episodes/" + id + "/stop").status, 200);
  EXPECT_EQ(request(s.http.port(), "DELETE", "/api/episodes/" + id).status, 204);
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes/" + id).status, 404);
}

TEST(EpisodesApi, OnlyTheNewestEndedEpisodesAreKept) {
  EpisodesServer s(3, 1, managerConfig(1, 8, 2));
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}})")));
    EXPECT_EQ(s.waitFor(ids.back(), "finished")["status"], "finished");
  }
  // Forgetting happens as an episode is created: one more makes the oldest go.
  const std::string last = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}})"));
  EXPECT_EQ(s.waitFor(last, "finished")["status"], "finished");
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes/" + ids[0]).status, 404);
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes/" + ids[2]).status, 200);
}

TEST(EpisodesApi, BadRequestsAreJsonErrorsNamingTheField) {
  EpisodesServer s;
  struct Case {
    const char* body;
    int status;
    const char* field;
  };
  for (const Case& c : {Case{R"({"policy": "naive"})", 400, "scene"},
                        Case{R"({"scene_id": "scene-1", "scene": {"kind": "simple", "seed": 1}})", 400, "scene"},
                        Case{R"({"scene_id": "scene-404"})", 404, "scene_id"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "policy": "telepathy"})", 422, "policy"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "criterion": "vibes"})", 422, "criterion"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "manual": "yes"})", 400, "manual"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1, "size": 2}})", 400, "scene.size"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "seed": -3})", 422, "seed"},
                        Case{R"({"scene": {"kind": "kitchen", "seed": 1}})", 422, "scene.kind"},
                        Case{R"({"scene": {"kind": 3, "seed": 1}})", 400, "scene.kind"},
                        Case{R"({"scene": {"kind": "simple", "seed": -1}})", 422, "scene.seed"},
                        Case{R"({"scene": {"kind": "simple", "seed": "x"}})", 400, "scene.seed"},
                        Case{R"({"scene": {"kind": "simple"}})", 400, "scene.seed"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1e400}})", 400, "scene.seed"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "seed": NaN})", 400, "seed"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": [1, 2]})", 400, "target"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"min_m": [0, 0, 0]}})", 400, "target.max_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"min_m": [0, 0], "max_m": [1, 1, 1]}})", 400, "target.min_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"min_m": [0, 0, 0], "max_m": [2, 1, 1]}})", 422, "target.max_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"min_m": [0, 0, 0], "max_m": [1e300, 1, 1]}})", 422, "target.max_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1], "colour": 1}})", 400, "target.colour"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"point_m": [0, 0]}})", 400, "target.point_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"point_m": [0, "x", 0]}})", 400, "target.point_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"point_m": [0, 0, 1e300]}})", 422, "target.point_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "target": {"point_m": [0, 0, 0], "min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]}})", 400, "target.point_m"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "params": 0.9})", 400, "params"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "params": [1]})", 400, "params"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "judge": "strict"})", 400, "judge"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "preset": 1})", 400, "preset"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "grasp_rule": ["any"]})", 400, "grasp_rule"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "baseline_arms": null})", 400, "baseline_arms"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "exec_check": "on"})", 400, "exec_check"},
                        Case{R"({"scene": {"kind": "simple", "seed": 1}, "setup": {}})", 400, "setup"}}) {
    const auto r = s.post("/api/episodes", c.body);
    EXPECT_EQ(r.status, c.status) << c.body;
    const auto j = nlohmann::json::parse(r.body);
    EXPECT_EQ(j["error"]["field"], c.field) << c.body;
  }
  EXPECT_EQ(request(s.http.port(), "GET", "/api/episodes/episode-77").status, 404);
  EXPECT_EQ(s.post("/api/episodes/episode-77/step").status, 404);
  const std::string automatic = idOf(s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 1}})"));
  EXPECT_EQ(s.post("/api/episodes/" + automatic + "/step").status, 409);  // not manual
}

// The request a backend is handed (and the stored one) carries the overrides and the point target.
TEST(EpisodesApi, OverridesAndAPointTargetReachTheBackendAndAreStored) {
  auto context = test::testContext();
  HttpServer http(EpisodesServer::config(), makeApiRouter(context));
  http.start();
  const auto created = request(http.port(), "POST", "/api/episodes", R"({
      "scene": {"kind": "simple", "seed": 1}, "manual": true,
      "params": {"perception": {"stability": {"quality_threshold": 0.9}}},
      "judge": {"lift_m": 0.1}, "target": {"point_m": [1.5, -0.25, 0.55]}})");
  ASSERT_EQ(created.status, 201) << created.body;
  const auto stored = context.episodes->log(idOf(created)).request;
  EXPECT_EQ(stored["params"], nlohmann::json::parse(R"({"perception": {"stability": {"quality_threshold": 0.9}}})"));
  EXPECT_EQ(stored["judge"], nlohmann::json::parse(R"({"lift_m": 0.1})"));
  EXPECT_EQ(stored["target"], nlohmann::json::parse(R"({"point_m": [1.5, -0.25, 0.55]})"));
  // The episode's view shows the target it was given (the browser's replay names it).
  const auto view = nlohmann::json::parse(request(http.port(), "GET", "/api/episodes/" + idOf(created)).body);
  EXPECT_EQ(view["labels"]["target"], stored["target"]);

  // Without overrides the stored request has no params or judge: it reads as it always did.
  const auto plain = request(http.port(), "POST", "/api/episodes",
                             R"({"scene": {"kind": "simple", "seed": 1}, "manual": true,
                                 "target": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]}})");
  ASSERT_EQ(plain.status, 201) << plain.body;
  const auto plain_stored = context.episodes->log(idOf(plain)).request;
  EXPECT_FALSE(plain_stored.contains("params"));
  EXPECT_FALSE(plain_stored.contains("judge"));
  const auto untargeted = idOf(request(http.port(), "POST", "/api/episodes",
                                       R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})"));
  EXPECT_FALSE(nlohmann::json::parse(request(http.port(), "GET", "/api/episodes/" + untargeted).body)["labels"]
                   .contains("target"));
  EXPECT_EQ(plain_stored["target"], nlohmann::json::parse(R"({"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]})"));
}

// Without a preset the backend is asked for the server's default (robot, what serves a real
// robot); a preset and the setup's overrides reach it as given, and the view's labels show the
// preset asked for.
TEST(EpisodesApi, ThePresetDefaultsToRobotAndItAndTheSetupsOverridesReachTheBackend) {
  auto context = test::testContext();
  HttpServer http(EpisodesServer::config(), makeApiRouter(context));
  http.start();
  const auto plain = request(http.port(), "POST", "/api/episodes",
                             R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})");
  ASSERT_EQ(plain.status, 201) << plain.body;
  const auto plain_stored = context.episodes->log(idOf(plain)).request;
  EXPECT_EQ(EpisodeRequest{}.preset, "robot");
  EXPECT_EQ(plain_stored["preset"], "robot");
  for (const char* field : {"grasp_rule", "baseline_arms", "exec_check"})
    EXPECT_FALSE(plain_stored.contains(field)) << field;
  EXPECT_EQ(nlohmann::json::parse(plain.body)["labels"]["preset"], "robot");

  const auto chosen = request(http.port(), "POST", "/api/episodes", R"({
      "scene": {"kind": "simple", "seed": 1}, "manual": true, "preset": "reference",
      "grasp_rule": "side_only", "baseline_arms": "ranked", "exec_check": true})");
  ASSERT_EQ(chosen.status, 201) << chosen.body;
  const auto stored = context.episodes->log(idOf(chosen)).request;
  EXPECT_EQ(stored["preset"], "reference");
  EXPECT_EQ(stored["grasp_rule"], "side_only");
  EXPECT_EQ(stored["baseline_arms"], "ranked");
  EXPECT_EQ(stored["exec_check"], true);
  const auto view = nlohmann::json::parse(request(http.port(), "GET", "/api/episodes/" + idOf(chosen)).body);
  EXPECT_EQ(view["labels"]["preset"], "reference");
}

// The request body's OpenAPI schema documents the preset (its default the server's) and the
// setup's overrides beside criterion.
TEST(EpisodesApi, TheOpenApiDocumentDescribesThePresetAndTheSetupsOverrides) {
  auto context = test::testContext();
  HttpServer http(EpisodesServer::config(), makeApiRouter(context));
  http.start();
  const auto doc = nlohmann::json::parse(request(http.port(), "GET", "/api/openapi.json").body);
  const auto& body = doc["paths"]["/api/episodes"]["post"]["requestBody"]["content"]["application/json"]["schema"];
  const auto& p = body["properties"];
  EXPECT_EQ(p["preset"]["enum"], nlohmann::json({"reference", "robot"}));
  EXPECT_EQ(p["preset"]["default"], "robot");
  EXPECT_EQ(p["grasp_rule"]["enum"], nlohmann::json({"any", "side_only", "actpermoma_side_only"}));
  EXPECT_EQ(p["baseline_arms"]["enum"], nlohmann::json({"reference", "ranked", "local_yaw"}));
  EXPECT_EQ(p["exec_check"]["type"], "boolean");
}

TEST(EpisodeRequestJson, WritesEveryFieldOfARequest) {
  EpisodeRequest r;
  r.scene = {{"kind", "simple"}};
  r.policy = "naive";
  r.criterion = "physical";
  r.preset = "reference";
  r.grasp_rule = "any";
  r.baseline_arms = "reference";
  r.exec_check = false;
  r.seed = 5;
  r.params = {{"ig_weight", 1.5}};
  r.judge = {{"lift_m", 0.1}};
  r.target = TargetBox{{0, 0, 0}, {0.1, 0.2, 0.3}};
  EXPECT_EQ(toJson(r), nlohmann::json::parse(R"({"scene": {"kind": "simple"}, "policy": "naive",
      "criterion": "physical", "preset": "reference", "grasp_rule": "any",
      "baseline_arms": "reference", "exec_check": false, "seed": 5, "params": {"ig_weight": 1.5},
      "judge": {"lift_m": 0.1}, "target": {"min_m": [0, 0, 0], "max_m": [0.1, 0.2, 0.3]}})"));
  r.target = TargetPoint{{1, 2, 3}};
  EXPECT_EQ(toJson(r)["target"], nlohmann::json::parse(R"({"point_m": [1, 2, 3]})"));
}

}  // namespace
}  // namespace apm::server
