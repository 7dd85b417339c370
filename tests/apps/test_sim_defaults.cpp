// The simulator backend's parameter table (GET /api/defaults) against the code it describes:
// each policy's listed configuration is its config struct's in-class defaults with the
// deterministic settings and the server's default setup, the judge's is GraspJudgeConfig's; the sweep's knobs' defaults are the
// structs'; each listed bound (policy and judge) is the policy factory's, the runner's and the
// configs' validators' (just outside: the backend says 422 naming the field and the runner itself
// refuses it; just inside: the episode opens). Overrides of the wrong type or unknown are 400
// naming the field, fixed settings and values a config's validation refuses 422; a point target
// picks the object under it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "../episode/episode_test_util.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/experiments/episode_setup.hpp"
#include "apm/experiments/judge_config_json.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

const SimEpisodeBackend& backend() {
  static const SimEpisodeBackend b([] {
    return std::shared_ptr<const experiments::EpisodeRunner>(
        &experiments::test::runner(), [](const experiments::EpisodeRunner*) {});
  });
  return b;
}

const sim::Scene& scene() {
  static const sim::Scene s = [] {
    sim::SceneGenConfig c = experiments::test::runner().config().scene;
    c.kind = sim::SceneKind::Complex;
    c.seed = 3;
    return sim::generateScene(c);
  }();
  return s;
}

bool isActPerMoMa(const std::string& policy) { return policy.rfind("actpermoma", 0) == 0; }

core::PerceptionConfig perceptionOf(const std::string& policy) {
  if (policy == "naive") return core::NaivePolicyConfig{}.perception;
  if (policy == "random") return core::RandomPolicyConfig{}.perception;
  if (policy == "breyer") return core::BreyerPolicyConfig{}.perception;
  return core::ActPerMoMaConfig{}.perception;
}

// What the test knows of the sweep's knobs, written against the structs and PolicyOverrides
// directly (not through the backend's table); every other parameter reaches the runner as a
// configuration override.
struct Known {
  std::function<double(const std::string& policy)> struct_default;
  std::function<void(experiments::PolicyOverrides&, double)> set;
  bool actpermoma_only;
};

const std::map<std::string, Known>& known() {
  static const std::map<std::string, Known> k{
      {"perception.stability.quality_threshold",
       {[](const std::string& p) { return perceptionOf(p).stability.quality_threshold; },
        [](experiments::PolicyOverrides& o, double v) { o.quality_threshold = v; }, false}},
      {"perception.stability.window_steps",
       {[](const std::string& p) { return double(perceptionOf(p).stability.window_steps); },
        [](experiments::PolicyOverrides& o, double v) { o.stable_window = static_cast<int>(v); },
        false}},
      {"ig_weight",
       {[](const std::string&) { return core::ActPerMoMaConfig{}.ig_weight; },
        [](experiments::PolicyOverrides& o, double v) { o.ig_weight = v; }, true}},
      {"momentum.grasp_mode_momentum",
       {[](const std::string&) { return core::ActPerMoMaConfig{}.momentum.grasp_mode_momentum; },
        [](experiments::PolicyOverrides& o, double v) { o.momentum = v; }, true}},
  };
  return k;
}

server::EpisodeRequest requestWith(const std::string& policy, const nlohmann::json& params) {
  server::EpisodeRequest r;
  r.scene = sim::sceneToJson(scene());
  r.policy = policy;
  r.seed = 3;
  r.params = params;
  return r;
}

nlohmann::json nested(const std::string& dotted, const nlohmann::json& value) {
  std::string p = "/" + dotted;
  for (char& ch : p)
    if (ch == '.') ch = '/';
  nlohmann::json j = nlohmann::json::object();
  j[nlohmann::json::json_pointer(p)] = value;
  return j;
}

// The backend's verdict: 0 when the episode opens, else the ApiError's status and field.
std::pair<int, std::string> backendVerdict(const server::EpisodeRequest& r) {
  try {
    (void)backend().open(r);
    return {0, ""};
  } catch (const server::ApiError& e) {
    return {e.status(), e.field()};
  }
}

// Whether the runner itself (spec validator, policy factory, config validation) refuses the
// override of `path` (under params, or judge when `judge`).
bool runnerRefuses(const std::string& policy, const std::string& path, bool judge,
                   const nlohmann::json& value) {
  experiments::EpisodeSpec spec;
  spec.policy = policy;
  spec.seed = 3;
  experiments::EpisodeConfigOverrides overrides;
  if (judge)
    overrides.judge = nested(path, value);
  else if (known().count(path))
    known().at(path).set(spec.overrides, value.get<double>());
  else
    overrides.policy = nested(path, value);
  if (!experiments::validateEpisodeSpec(spec).empty()) return true;
  try {
    (void)experiments::test::runner().open(scene(), spec, std::nullopt, overrides);
    return false;
  } catch (const std::invalid_argument&) {
    return true;
  }
}

nlohmann::json valueOf(double v, bool integer) {
  return integer ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v);
}

// The config struct's in-class defaults as every episode runs them: no wall-clock A* budget,
// one IG thread, the variant's flags, Random's seed derived from the episode's (seed 0 here),
// and the server's default setup (the robot preset in a simple scene): its executability check,
// its grasp rule (any: no top grasp dropped), the rule's top-grasp angle in the detector.
nlohmann::json expectedConfig(const std::string& policy) {
  const experiments::EpisodeSetup setup =
      experiments::presetSetup(experiments::Preset::Robot, sim::SceneKind::Simple);
  nlohmann::json c;
  if (policy == "naive") c = io::toJson(core::NaivePolicyConfig{});
  if (policy == "random") c = io::toJson(core::RandomPolicyConfig{});
  if (policy == "breyer") c = io::toJson(core::BreyerPolicyConfig{});
  if (isActPerMoMa(policy)) c = io::toJson(core::ActPerMoMaConfig{});
  c["astar"]["max_time_per_goal_s"] = 0.0;
  if (c.contains("ig")) c["ig"]["num_threads"] = 1;
  if (policy == "random") c["seed"] = 0x72616e646f6dULL;
  if (policy == "actpermoma_ig_only") c["ig_only"] = true;
  if (policy == "actpermoma_no_weights") c["no_weights"] = true;
  if (isActPerMoMa(policy)) c["exec_check"]["enabled"] = setup.exec_check;
  const bool drops = experiments::dropsTopGrasps(setup.grasp_rule, policy);
  c["perception"]["top_grasp_max_angle_rad"] = drops ? experiments::kTopGraspAngleFromDownRad : 0.0;
  c["grasp_detector"] = io::toJson(core::AntipodalGraspDetectorConfig{});
  c["grasp_detector"]["reject_top_grasps"] = drops && setup.top_grasps_dropped_in_detector;
  if (drops && setup.top_grasps_dropped_in_detector)
    c["grasp_detector"]["top_grasp_min_down_z"] = std::cos(experiments::kTopGraspAngleFromDownRad);
  c["detector"] = "geometric";
  return c;
}

nlohmann::json::json_pointer pointerOf(const std::string& dotted) {
  std::string p = "/" + dotted;
  for (char& ch : p)
    if (ch == '.') ch = '/';
  return nlohmann::json::json_pointer(p);
}

TEST(SimDefaults, EveryPolicyListsItsFullConfigurationItsParametersAndItsFixedSettings) {
  const auto d = backend().defaults();
  for (const std::string& policy : backend().policies()) {
    ASSERT_TRUE(d["policies"].contains(policy)) << policy;
    const auto& entry = d["policies"][policy];
    EXPECT_EQ(entry["config"], expectedConfig(policy)) << policy;
    std::set<std::string> listed;
    for (const auto& p : entry["params"]) {
      const std::string path = p["path"];
      listed.insert(path);
      ASSERT_TRUE(entry["config"].contains(pointerOf(path))) << policy << " " << path;
      EXPECT_EQ(p["default"], entry["config"].at(pointerOf(path))) << policy << " " << path;
      if (known().count(path)) {
        EXPECT_EQ(p["default"].get<double>(), known().at(path).struct_default(policy))
            << policy << " " << path;
      }
      EXPECT_TRUE(p["type"] == "number" || p["type"] == "integer") << p.dump();
      EXPECT_EQ(p["type"] == "integer", p["default"].is_number_integer()) << p.dump();
      EXPECT_TRUE(p["unit"].is_string() && p["description"].is_string()) << p.dump();
    }
    for (const auto& [path, k] : known())
      EXPECT_EQ(listed.count(path), !k.actpermoma_only || isActPerMoMa(policy))
          << policy << " " << path;
    EXPECT_TRUE(listed.count("max_views")) << policy;
    std::set<std::string> fixed;
    // The learnt detector's settings are in its own object (params.vgn_detector).
    nlohmann::json with_vgn = entry["config"];
    with_vgn["vgn_detector"] = d["detectors"][1]["config"];
    for (const auto& f : entry["fixed"]) {
      fixed.insert(f["path"]);
      EXPECT_TRUE(with_vgn.contains(pointerOf(f["path"]))) << f.dump();
    }
    EXPECT_TRUE(fixed.count("vgn_detector.network.num_threads")) << policy;
    EXPECT_TRUE(fixed.count("astar.max_time_per_goal_s")) << policy;
    EXPECT_EQ(fixed.count("ig.num_threads"), entry["config"].contains("ig")) << policy;
    EXPECT_EQ(fixed.count("seed"), policy == "random") << policy;
  }
  EXPECT_EQ(d["criteria"].size(), 2u);
  ASSERT_EQ(d["detectors"].size(), 2u);
  EXPECT_EQ(d["detectors"][0]["name"], "geometric");
  EXPECT_EQ(d["detectors"][1]["name"], "vgn");
  EXPECT_EQ(d["detectors"][1]["config"], experiments::defaultVgnDetectorJson());
  EXPECT_EQ(d["detectors"][1]["config"]["network"]["num_threads"], 1);
  EXPECT_EQ(d["judge"]["config"], experiments::judgeConfigJson());
  // GraspJudgeConfig's defaults, read back into a default struct field by field.
  sim::GraspJudgeConfig judge;
  judge.lift_m = 1.0;
  experiments::fromJson(d["judge"]["config"], judge, "judge");
  EXPECT_EQ(judge.lift_m, sim::GraspJudgeConfig{}.lift_m);
  EXPECT_EQ(judge.finger_force_n, 28.0);
  EXPECT_GE(d["judge"]["params"].size(), 10u);
  for (const auto& p : d["judge"]["params"])
    EXPECT_EQ(p["default"], d["judge"]["config"][p["path"].get<std::string>()]) << p.dump();
}

// Just outside and just inside each bound of each listed parameter.
struct Probe {
  double outside;
  double inside;
  bool server_bound;  // the server's cost limit: the runner itself would take the value
};
std::vector<Probe> probesOf(const nlohmann::json& p) {
  const bool integer = p["type"] == "integer";
  const double step = integer ? 1.0 : 1e-6;
  std::vector<Probe> probes;
  const double lo = p["min"];
  probes.push_back(p["min_exclusive"] ? Probe{lo, lo + step, p["min_by"] == "server"}
                                      : Probe{lo - step, lo, p["min_by"] == "server"});
  if (p.contains("max")) {
    const double hi = p["max"];
    probes.push_back(p["max_exclusive"] ? Probe{hi, hi - step, p["max_by"] == "server"}
                                        : Probe{hi + step, hi, p["max_by"] == "server"});
  }
  return probes;
}

// Probes one listed parameter (of `policy`'s params, or the judge's); returns the probe count.
int probeBounds(const std::string& policy, const nlohmann::json& p, bool judge) {
  const std::string path = p["path"];
  const bool integer = p["type"] == "integer";
  const std::string field = (judge ? "judge." : "params.") + path;
  int probes = 0;
  for (const Probe& b : probesOf(p)) {
    const std::string where = policy + " " + field + " = ";
    server::EpisodeRequest out = requestWith(policy, nlohmann::json::object());
    server::EpisodeRequest in = out;
    (judge ? out.judge : out.params) = nested(path, valueOf(b.outside, integer));
    (judge ? in.judge : in.params) = nested(path, valueOf(b.inside, integer));
    const auto refused = backendVerdict(out);
    EXPECT_EQ(refused.first, 422) << where << b.outside;
    EXPECT_EQ(refused.second, field) << where << b.outside;
    if (!b.server_bound) {
      EXPECT_TRUE(runnerRefuses(policy, path, judge, valueOf(b.outside, integer)))
          << where << b.outside << ": the runner takes it";
    }
    const auto opened = backendVerdict(in);
    EXPECT_EQ(opened.first, 0) << where << b.inside << ": " << opened.second;
    probes += 2;
  }
  return probes;
}

TEST(SimDefaults, EachListedBoundIsTheRunnersJustOutsideRefusedJustInsideOpened) {
  const auto d = backend().defaults();
  int probes = 0;
  int expected = 0;
  for (const std::string& policy : backend().policies())
    for (const auto& p : d["policies"][policy]["params"]) {
      probes += probeBounds(policy, p, false);
      expected += p.contains("max") ? 4 : 2;
    }
  for (const auto& p : d["judge"]["params"]) {
    probes += probeBounds("actpermoma", p, true);
    expected += p.contains("max") ? 4 : 2;
  }
  EXPECT_EQ(probes, expected);
  // The table as it stands: 6 policies x (10 two-sided, 5 of them the server's memory bounds, + 2
  // one-sided common parameters), the IG step (two-sided) for 4, ActPerMoMa's 5 (one-sided) for
  // 3, Breyer's 4 and Random's 2 (one-sided); the judge's 19 (10 two-sided).
  EXPECT_EQ(probes, 6 * 44 + 4 * 4 + 3 * 10 + 8 + 4 + (10 * 4 + 9 * 2));
}

TEST(SimDefaults, UnknownMistypedFixedOrRefusedOverridesNameTheField) {
  struct Case {
    const char* policy;
    const char* params;
    const char* judge;
    int status;
    const char* field;
  };
  for (const Case& c : {
           Case{"naive", R"({"ig_weight": 1})", "{}", 400, "params.ig_weight"},
           Case{"actpermoma", R"({"perception": {"stability": {"window_steps": 2.5}}})", "{}", 400,
                "params.perception.stability.window_steps"},
           Case{"actpermoma", R"({"ig_weight": "high"})", "{}", 400, "params.ig_weight"},
           Case{"actpermoma", R"({"ig_weight": true})", "{}", 400, "params.ig_weight"},
           Case{"breyer", R"({"perception": {"tsdf": {"voxel_size_m": 0.01}}})", "{}", 400,
                "params.perception.tsdf.voxel_size_m"},
           Case{"random", R"({"perception": 3})", "{}", 400, "params.perception"},
           Case{"actpermoma", R"({"ig_weight": {}})", "{}", 400, "params.ig_weight"},
           Case{"breyer", R"({"camera_heights_m": [1.0, "x"]})", "{}", 400,
                "params.camera_heights_m"},
           Case{"actpermoma", R"({"views": {"sampling": 2}})", "{}", 400, "params.views.sampling"},
           Case{"actpermoma", "{}", R"({"gentleness": 1})", 400, "judge.gentleness"},
           Case{"actpermoma", "{}", R"({"lift_m": "high"})", 400, "judge.lift_m"},
           Case{"actpermoma", "{}", R"({"solver_iterations": 2.5})", 400,
                "judge.solver_iterations"},
           Case{"actpermoma", "{}", "[]", 400, "judge"},
           // Out of the table's range.
           Case{"actpermoma", "{}", R"({"lift_m": 0})", 422, "judge.lift_m"},
           Case{"breyer", R"({"ig": {"march_step_voxels": 9}})", "{}", 422,
                "params.ig.march_step_voxels"},
           // Not in the table: the config's own validation.
           Case{"actpermoma", R"({"perception": {"tsdf": {"resolution": 1}}})", "{}", 422,
                "params.perception.tsdf.resolution"},
           Case{"actpermoma", R"({"views": {"sampling": "every_day"}})", "{}", 422,
                "params.views.sampling"},
           Case{"naive", R"({"grasp_detector": {"quality_threshold": 1.5}})", "{}", 422,
                "params.grasp_detector.quality_threshold"},
           Case{"actpermoma", "{}", R"({"dynamic_friction": 0.9})", 422, "judge.dynamic_friction"},
           // Fixed.
           Case{"random", R"({"astar": {"max_time_per_goal_s": 0.03}})", "{}", 422,
                "params.astar.max_time_per_goal_s"},
           Case{"breyer", R"({"ig": {"num_threads": 4}})", "{}", 422, "params.ig.num_threads"},
           Case{"random", R"({"seed": 5})", "{}", 422, "params.seed"},
           Case{"actpermoma", R"({"no_weights": true})", "{}", 422, "params.no_weights"},
       }) {
    server::EpisodeRequest r = requestWith(c.policy, nlohmann::json::parse(c.params));
    r.judge = nlohmann::json::parse(c.judge);
    const auto verdict = backendVerdict(r);
    EXPECT_EQ(verdict.first, c.status) << c.policy << " " << c.params << " " << c.judge;
    EXPECT_EQ(verdict.second, c.field) << c.policy << " " << c.params << " " << c.judge;
  }
  try {
    (void)backend().open(requestWith("actpermoma", {{"ig", {{"num_threads", 2}}}}));
    ADD_FAILURE() << "a fixed setting was taken";
  } catch (const server::ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("fixed so that the same seed gives the same episode"),
              std::string::npos)
        << e.what();
  }
  // Empty nested objects override nothing; a fixed setting may be sent with its value.
  EXPECT_EQ(backendVerdict(requestWith("naive", nlohmann::json::parse(R"({"perception": {}})"))).first, 0);
  EXPECT_EQ(backendVerdict(requestWith("actpermoma", nlohmann::json::parse(
                                                         R"({"ig": {"num_threads": 1}})")))
                .first,
            0);
}

TEST(SimDefaults, APointTargetPicksTheObjectUnderItWithARoughBoxAroundIt) {
  const std::size_t other = scene().target_index == 0 ? 1 : 0;
  const core::Aabb box = sim::objectWorldAabb(scene(), other);
  const Eigen::Vector3d c = box.center();
  // On the object's top face, as a click on it lands.
  server::EpisodeRequest r = requestWith("random", nlohmann::json::object());
  r.target = server::TargetPoint{{c.x(), c.y(), box.max_m.z()}};
  const auto handle = backend().open(r);
  ASSERT_TRUE(handle->step());
  const auto base = handle->lastSnapshot()["base"];
  // The rough box is the object's bounds grown evenly in x and y: the robot starts 2 m from the
  // object's centre in the plane.
  EXPECT_NEAR(std::hypot(base["x_m"].get<double>() - c.x(), base["y_m"].get<double>() - c.y()), 2.0,
              1e-6);

  r.target = server::TargetPoint{{9.0, 9.0, 0.5}};
  const auto nowhere = backendVerdict(r);
  EXPECT_EQ(nowhere.first, 422);
  EXPECT_EQ(nowhere.second, "target.point_m");
}

}  // namespace
}  // namespace apm::app
