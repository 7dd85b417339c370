// The server's simulator backend over HTTP: an episode created by REST on a generated scene runs
// to the end on a worker and gives the record run() gives for the same spec (the robot preset
// unless the request names one); a manual one steps; GET /api/defaults lists the presets.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <cmath>
#include <thread>
#include <utility>
#include <vector>

#include "../episode/episode_test_util.hpp"
#include "../server/http_client.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/app/sim_scene_source.hpp"
#include "apm/experiments/episode_json.hpp"
#include "apm/server/api.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/http_server.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

struct SimServer {
  SimServer() : http(config(), server::makeApiRouter(context())) { http.start(); }
  static server::ServerConfig config() {
    server::ServerConfig c;
    c.port = 0;
    return c;
  }
  static server::ApiContext context() {
    server::EpisodeManagerConfig episodes;
    episodes.workers = 1;
    episodes.max_active = 4;
    episodes.max_kept = 100;
    server::ApiContext c;
    c.info = {"t", "t"};
    c.scenes = std::make_shared<server::SceneRegistry>(
        std::make_shared<SimSceneSource>(experiments::test::runner().config().scene));
    c.episodes = std::make_shared<server::EpisodeManager>(
        std::make_shared<SimEpisodeBackend>([] {
          return std::shared_ptr<const experiments::EpisodeRunner>(
              &experiments::test::runner(), [](const experiments::EpisodeRunner*) {});
        }),
        episodes);
    return c;
  }
  nlohmann::json post(const std::string& target, const std::string& body) {
    return nlohmann::json::parse(server::test::request(http.port(), "POST", target, body).body);
  }
  nlohmann::json get(const std::string& target) {
    return nlohmann::json::parse(server::test::request(http.port(), "GET", target).body);
  }
  server::HttpServer http;
};

// The spec of a REST episode on simple scene 7 without a preset: the server's default, robot.
experiments::EpisodeSpec serverDefaultSpec() {
  experiments::EpisodeSpec spec;
  spec.policy = "actpermoma";
  spec.scene_kind = sim::SceneKind::Simple;
  spec.seed = 7;
  spec.preset = experiments::Preset::Robot;
  return spec;
}

TEST(SimEpisodeBackend, ARestEpisodeIsTheEpisodeRunGives) {
  SimServer s;
  const auto created =
      s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 7}, "policy": "actpermoma"})");
  ASSERT_TRUE(created.contains("id")) << created.dump();
  nlohmann::json e;
  for (int i = 0; i < 6000; ++i) {
    e = s.get("/api/episodes/" + created["id"].get<std::string>());
    if (e["status"] != "queued" && e["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(e["status"], "finished") << e.dump();
  EXPECT_EQ(e["result"]["spec"]["preset"], "robot");
  const experiments::EpisodeResult expected = experiments::test::runner().run(serverDefaultSpec());
  EXPECT_EQ(e["result"]["outcome"], experiments::toString(expected.outcome));
  EXPECT_EQ(e["result"]["steps"], expected.steps);
  EXPECT_EQ(e["result"]["base_distance_m"].get<double>(), expected.base_distance_m);
  EXPECT_EQ(e["steps"], expected.steps);
  EXPECT_TRUE(e["last_snapshot"].contains("decision")) << e["last_snapshot"].dump().substr(0, 200);
  const auto steps = s.get("/api/episodes/" + created["id"].get<std::string>() + "/steps");
  EXPECT_EQ(steps.size(), static_cast<std::size_t>(expected.steps));
}

// Polls until the episode has ended.
nlohmann::json ended(SimServer& s, const std::string& id) {
  nlohmann::json e;
  for (int i = 0; i < 6000; ++i) {
    e = s.get("/api/episodes/" + id);
    if (e["status"] != "queued" && e["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return e;
}

// A quality threshold of 0.99 reaches the episode: its spec and the configuration it ran with
// carry it, it is the episode run() gives with that override, and on this seed it changes what
// the robot does (the default episode's grasp is below 0.99, so this one grasps another).
TEST(SimEpisodeBackend, AParamsOverrideReachesTheEpisode) {
  SimServer s;
  const auto created = s.post("/api/episodes", R"({"scene": {"kind": "simple", "seed": 7},
      "policy": "actpermoma",
      "params": {"perception": {"stability": {"quality_threshold": 0.99}}}})");
  ASSERT_TRUE(created.contains("id")) << created.dump();
  const auto e = ended(s, created["id"]);
  ASSERT_EQ(e["status"], "finished") << e.dump().substr(0, 300);
  const auto& result = e["result"];
  EXPECT_EQ(result["spec"]["overrides"]["quality_threshold"], 0.99) << result["spec"].dump();
  const auto config = nlohmann::json::parse(result["config_json"].get<std::string>());
  EXPECT_EQ(config["policy"]["perception"]["stability"]["quality_threshold"], 0.99);
  EXPECT_EQ(config["policy"]["grasp_detector"]["quality_threshold"], 0.99);

  experiments::EpisodeSpec spec = serverDefaultSpec();
  const experiments::EpisodeResult plain = experiments::test::runner().run(spec);
  spec.overrides.quality_threshold = 0.99;
  const experiments::EpisodeResult strict = experiments::test::runner().run(spec);
  EXPECT_EQ(result["outcome"], experiments::toString(strict.outcome));
  EXPECT_EQ(result["steps"], strict.steps);
  EXPECT_EQ(result["base_distance_m"].get<double>(), strict.base_distance_m);
  // The default episode grasps at quality 0.988; with q_th 0.99 the robot grasps another grasp.
  ASSERT_FALSE(plain.attempts.empty());
  ASSERT_FALSE(strict.attempts.empty());
  EXPECT_LT(plain.lastGraspQuality(), 0.99);
  EXPECT_GE(strict.lastGraspQuality(), 0.99);
  ASSERT_FALSE(result["attempts"].empty());
  EXPECT_EQ(result["attempts"].back()["quality"].get<double>(), strict.lastGraspQuality());
}

// Any other field of the policy's configuration, and the judge's, reach the episode through the
// runner's configuration overrides: the record shows them, it is the episode the runner gives
// with them, and the view budget of 3 ends it (the default episode takes longer).
TEST(SimEpisodeBackend, AnOverrideOfAnyFieldAndOfTheJudgeReachesTheEpisode) {
  SimServer s;
  const nlohmann::json params{{"max_views", 3}, {"ig", {{"march_step_voxels", 1.5}}}};
  const nlohmann::json judge{{"lift_m", 0.08}, {"finger_force_n", 20.0}};
  const auto created = s.post("/api/episodes", nlohmann::json{{"scene", {{"kind", "simple"},
                                                                         {"seed", 7}}},
                                                              {"policy", "actpermoma"},
                                                              {"params", params},
                                                              {"judge", judge}}
                                                   .dump());
  ASSERT_TRUE(created.contains("id")) << created.dump();
  const auto e = ended(s, created["id"]);
  ASSERT_EQ(e["status"], "finished") << e.dump().substr(0, 300);
  const auto& result = e["result"];
  const auto config = nlohmann::json::parse(result["config_json"].get<std::string>());
  EXPECT_EQ(config["policy"]["max_views"], 3);
  EXPECT_EQ(config["policy"]["ig"]["march_step_voxels"], 1.5);
  EXPECT_EQ(config["runner"]["max_views"], 3);
  EXPECT_EQ(config["grasp_execution"]["judge"]["lift_m"], 0.08);
  EXPECT_EQ(config["grasp_execution"]["judge"]["finger_force_n"], 20.0);
  EXPECT_LE(result["steps"].get<int>(), 3);

  const experiments::EpisodeSpec spec = serverDefaultSpec();
  EXPECT_GT(experiments::test::runner().run(spec).steps, 3);
  sim::SceneGenConfig gen = experiments::test::runner().config().scene;
  gen.kind = spec.scene_kind;
  gen.seed = spec.seed;
  const auto session =
      experiments::test::runner().open(sim::generateScene(gen), spec, std::nullopt, {params, judge});
  session->runToEnd();
  const experiments::EpisodeResult expected = session->result();
  EXPECT_EQ(result["outcome"], experiments::toString(expected.outcome));
  EXPECT_EQ(result["steps"], expected.steps);
  EXPECT_EQ(result["base_distance_m"].get<double>(), expected.base_distance_m);
  EXPECT_EQ(config, nlohmann::json::parse(expected.config_json));
}

TEST(SimEpisodeBackend, AFixedSettingIs422AndAnUnknownField400OverHttp) {
  SimServer s;
  const auto post = [&](const nlohmann::json& params, const nlohmann::json& judge) {
    return server::test::request(s.http.port(), "POST", "/api/episodes",
                                 nlohmann::json{{"scene", {{"kind", "simple"}, {"seed", 7}}},
                                                {"policy", "actpermoma"},
                                                {"params", params},
                                                {"judge", judge}}
                                     .dump());
  };
  const auto fixed = post({{"astar", {{"max_time_per_goal_s", 0.03}}}}, nlohmann::json::object());
  EXPECT_EQ(fixed.status, 422);
  const auto fixed_error = nlohmann::json::parse(fixed.body)["error"];
  EXPECT_EQ(fixed_error["field"], "params.astar.max_time_per_goal_s");
  EXPECT_NE(fixed_error["message"].get<std::string>().find("same seed gives the same episode"),
            std::string::npos)
      << fixed.body;
  const auto unknown = post(nlohmann::json::object(), {{"lift_height_m", 0.1}});
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(nlohmann::json::parse(unknown.body)["error"]["field"], "judge.lift_height_m");
  const auto refused = post({{"perception", {{"tsdf", {{"resolution", 1}}}}}},
                            nlohmann::json::object());
  EXPECT_EQ(refused.status, 422);
  EXPECT_EQ(nlohmann::json::parse(refused.body)["error"]["field"],
            "params.perception.tsdf.resolution");
}

TEST(SimEpisodeBackend, AManualEpisodeStepsAndStops) {
  SimServer s;
  const auto scene = s.post("/api/scenes", R"({"kind": "complex", "seed": 3})");
  const auto created = s.post("/api/episodes", R"({"scene_id": ")" +
                                                   scene["id"].get<std::string>() +
                                                   R"(", "policy": "random", "manual": true})");
  const std::string id = created["id"];
  EXPECT_EQ(created["status"], "paused");
  EXPECT_EQ(s.post("/api/episodes/" + id + "/step", "{}")["steps"], 1);
  EXPECT_EQ(s.post("/api/episodes/" + id + "/step", "{}")["steps"], 2);
  const auto stopped = s.post("/api/episodes/" + id + "/stop", "{}");
  EXPECT_EQ(stopped["status"], "stopped");
  EXPECT_EQ(stopped["result"]["outcome"], "abort");
  EXPECT_EQ(stopped["result"]["detail"], "stopped after 2 steps");
}

TEST(SimEpisodeBackend, AUserBoxPicksTheObjectAndBecomesTheRoughTarget) {
  SimServer s;
  const auto scene = s.post("/api/scenes", R"({"kind": "complex", "seed": 3})");
  const sim::Scene parsed = sim::sceneFromJson(scene["scene"]);
  // A 10 cm box around an object other than the scene's target.
  const std::size_t other = parsed.target_index == 0 ? 1 : 0;
  const Eigen::Vector3d c = sim::objectWorldAabb(parsed, other).center();
  const nlohmann::json target{{"min_m", {c.x() - 0.05, c.y() - 0.05, c.z() - 0.05}},
                              {"max_m", {c.x() + 0.05, c.y() + 0.05, c.z() + 0.05}}};
  const auto created = s.post("/api/episodes", nlohmann::json{{"scene_id", scene["id"]},
                                                              {"policy", "random"},
                                                              {"manual", true},
                                                              {"target", target}}
                                                   .dump());
  ASSERT_TRUE(created.contains("id")) << created.dump();
  const auto stepped = s.post("/api/episodes/" + created["id"].get<std::string>() + "/step", "{}");
  // The robot starts 2 m from the picked box and looks at it.
  const auto& base = stepped["last_snapshot"]["base"];
  ASSERT_TRUE(base.is_object()) << stepped["last_snapshot"].dump().substr(0, 300);
  const double dx = base["x_m"].get<double>() - c.x();
  const double dy = base["y_m"].get<double>() - c.y();
  EXPECT_NEAR(std::hypot(dx, dy), 2.0, 1e-6);

  const nlohmann::json nowhere{{"min_m", {9.0, 9.0, 0.5}}, {"max_m", {9.1, 9.1, 0.6}}};
  const auto missed = server::test::request(
      s.http.port(), "POST", "/api/episodes",
      nlohmann::json{{"scene_id", scene["id"]}, {"target", nowhere}}.dump());
  EXPECT_EQ(missed.status, 422);
  EXPECT_EQ(nlohmann::json::parse(missed.body)["error"]["field"], "target");
  const nlohmann::json inverted{{"min_m", {1.0, 1.0, 1.0}}, {"max_m", {0.9, 1.1, 1.1}}};
  const auto bad = server::test::request(
      s.http.port(), "POST", "/api/episodes",
      nlohmann::json{{"scene_id", scene["id"]}, {"target", inverted}}.dump());
  EXPECT_EQ(bad.status, 422);
}

// A manual episode's view right after it was created (its spec and config are set at opening).
nlohmann::json openedEpisode(SimServer& s, const nlohmann::json& setup) {
  nlohmann::json body{{"scene", {{"kind", "simple"}, {"seed", 7}}}, {"policy", "actpermoma"},
                      {"manual", true}};
  body.update(setup);
  const auto created = s.post("/api/episodes", body.dump());
  EXPECT_TRUE(created.contains("id")) << created.dump();
  (void)s.post("/api/episodes/" + created.value("id", "") + "/stop", "{}");
  return created;
}

nlohmann::json setupOf(const experiments::EpisodeSpec& spec) {
  return experiments::toJson(experiments::resolvedSetup(spec));
}

// Without a preset the episode runs the robot preset, stored in its spec and its config with the
// setup it resolves to; "reference" and the setup's overrides reach the spec the same way.
TEST(SimEpisodeBackend, ThePresetIsRobotByDefaultAndTheRequestsWhenGiven) {
  SimServer s;
  const auto plain = openedEpisode(s, nlohmann::json::object());
  EXPECT_EQ(plain["result"]["spec"]["preset"], "robot") << plain["result"]["spec"].dump();
  EXPECT_EQ(plain["labels"]["preset"], "robot");
  auto config = nlohmann::json::parse(plain["result"]["config_json"].get<std::string>());
  EXPECT_EQ(config["preset"], "robot");
  EXPECT_EQ(config["setup"], setupOf(serverDefaultSpec()));
  EXPECT_EQ(config["setup"]["exec_check"], true);

  const auto reference = openedEpisode(s, {{"preset", "reference"}});
  EXPECT_EQ(reference["result"]["spec"]["preset"], "reference");
  EXPECT_EQ(reference["labels"]["preset"], "reference");
  experiments::EpisodeSpec spec = serverDefaultSpec();
  spec.preset = experiments::Preset::Reference;
  config = nlohmann::json::parse(reference["result"]["config_json"].get<std::string>());
  EXPECT_EQ(config["preset"], "reference");
  EXPECT_EQ(config["setup"], setupOf(spec));
  EXPECT_EQ(config["setup"]["exec_check"], false);

  const auto overridden = openedEpisode(
      s, {{"preset", "reference"}, {"grasp_rule", "side_only"}, {"baseline_arms", "ranked"},
          {"exec_check", true}});
  const auto& o = overridden["result"]["spec"]["overrides"];
  EXPECT_EQ(o, nlohmann::json::parse(
                   R"({"grasp_rule": "side_only", "baseline_arms": "ranked", "exec_check": true})"));
  config = nlohmann::json::parse(overridden["result"]["config_json"].get<std::string>());
  EXPECT_EQ(config["setup"]["grasp_rule"], "side_only");
  EXPECT_EQ(config["setup"]["baseline_arms"], "ranked");
  EXPECT_EQ(config["setup"]["exec_check"], true);
  // The rule reaches the policy: it drops top grasps at pi/4.
  EXPECT_EQ(config["policy"]["perception"]["top_grasp_max_angle_rad"],
            experiments::kTopGraspAngleFromDownRad);
}

TEST(SimEpisodeBackend, AnUnknownPresetOrSetupValueIs422NamingItsField) {
  SimServer s;
  for (const auto& [field, value] :
       {std::pair{"preset", "lab"}, {"grasp_rule", "from_above"}, {"baseline_arms", "both"}}) {
    const nlohmann::json body{{"scene", {{"kind", "simple"}, {"seed", 7}}}, {field, value}};
    const auto r = server::test::request(s.http.port(), "POST", "/api/episodes", body.dump());
    EXPECT_EQ(r.status, 422) << field << ": " << r.body;
    const auto error = nlohmann::json::parse(r.body)["error"];
    EXPECT_EQ(error["field"], field) << r.body;
    EXPECT_NE(error["message"].get<std::string>().find(value), std::string::npos) << r.body;
  }
  const auto mistyped = server::test::request(s.http.port(), "POST", "/api/episodes",
                                              R"({"scene": {"kind": "simple", "seed": 7}, "exec_check": 1})");
  EXPECT_EQ(mistyped.status, 400) << mistyped.body;
  EXPECT_EQ(nlohmann::json::parse(mistyped.body)["error"]["field"], "exec_check");
}

// GET /api/defaults lists both presets, each with a description and its setup for every scene
// kind the server generates, and says which one episodes and sweeps run without asking.
TEST(SimEpisodeBackend, TheDefaultsListBothPresetsWithTheirSetupPerSceneKind) {
  SimServer s;
  const auto d = s.get("/api/defaults");
  EXPECT_EQ(d["default_preset"], "robot");
  EXPECT_EQ(d["default_sweep_presets"], nlohmann::json({"reference"}));
  ASSERT_EQ(d["presets"].size(), 2u) << d["presets"].dump();
  const std::vector<std::pair<const char*, experiments::Preset>> presets{
      {"reference", experiments::Preset::Reference}, {"robot", experiments::Preset::Robot}};
  for (std::size_t i = 0; i < presets.size(); ++i) {
    const auto& p = d["presets"][i];
    EXPECT_EQ(p["name"], presets[i].first);
    EXPECT_FALSE(p["description"].get<std::string>().empty());
    ASSERT_EQ(p["setups"].size(), d["scene_kinds"].size()) << p.dump();
    for (const auto& kind : d["scene_kinds"]) {
      const auto setup = experiments::presetSetup(presets[i].second,
                                                  sim::sceneKindFromName(kind.get<std::string>()));
      EXPECT_EQ(p["setups"][kind.get<std::string>()], experiments::toJson(setup)) << kind;
    }
  }
  EXPECT_EQ(d["presets"][1]["setups"]["complex_hard"]["grasp_rule"], "side_only");
  EXPECT_EQ(d["presets"][0]["setups"]["simple"]["baseline_arms"], "reference");
  EXPECT_EQ(d["presets"][1]["setups"]["simple"]["baseline_arms"], "ranked");
  EXPECT_EQ(d["grasp_rules"].size(), experiments::graspRuleNames().size());
  EXPECT_EQ(d["baseline_arms"].size(), experiments::baselineArmsNames().size());
}

TEST(SimEpisodeBackend, AnUnreadableSceneIs422NamingTheScene) {
  const SimEpisodeBackend backend([]() -> std::shared_ptr<const experiments::EpisodeRunner> {
    ADD_FAILURE() << "no runner needed for a bad request";
    return nullptr;
  });
  server::EpisodeRequest r;
  r.scene = {{"version", 1}};
  try {
    (void)backend.open(r);
    FAIL() << "no error";
  } catch (const server::ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.field(), "scene");
  }
}

}  // namespace
}  // namespace apm::app
