// The simulator backend's parameter table (GET /api/defaults) against the code it describes:
// every listed default is the config struct's in-class default, and each listed bound is the
// policy factory's and spec validator's (just outside: the backend says 422 naming the field and
// the runner itself refuses it; just inside: the episode opens). Overrides of the wrong type or
// unknown are 400 naming the field; a point target picks the object under it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "../episode/episode_test_util.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/experiments/judge_config_json.hpp"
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

// What the test knows of each parameter, written against the structs and PolicyOverrides
// directly (not through the backend's table).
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

// Whether the runner itself (spec validator and policy factory) refuses the override.
bool runnerRefuses(const std::string& policy, const Known& k, double value) {
  experiments::EpisodeSpec spec;
  spec.policy = policy;
  spec.seed = 3;
  k.set(spec.overrides, value);
  if (!experiments::validateEpisodeSpec(spec).empty()) return true;
  try {
    (void)experiments::test::runner().open(scene(), spec);
    return false;
  } catch (const std::invalid_argument&) {
    return true;
  }
}

nlohmann::json valueOf(double v, bool integer) {
  return integer ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v);
}

TEST(SimDefaults, EveryPolicyListsItsParametersWithTheStructsDefaults) {
  const auto d = backend().defaults();
  for (const std::string& policy : backend().policies()) {
    ASSERT_TRUE(d["policies"].contains(policy)) << policy;
    std::set<std::string> listed;
    for (const auto& p : d["policies"][policy]["params"]) {
      const std::string path = p["path"];
      listed.insert(path);
      ASSERT_TRUE(known().count(path)) << policy << ": the test does not know " << path;
      EXPECT_EQ(p["default"].get<double>(), known().at(path).struct_default(policy))
          << policy << " " << path;
      EXPECT_TRUE(p["type"] == "number" || p["type"] == "integer") << p.dump();
      EXPECT_TRUE(p["unit"].is_string() && p["description"].is_string()) << p.dump();
    }
    for (const auto& [path, k] : known())
      EXPECT_EQ(listed.count(path), !k.actpermoma_only || isActPerMoMa(policy))
          << policy << " " << path;
  }
  EXPECT_EQ(d["criteria"].size(), 2u);
  EXPECT_EQ(d["judge"]["config"], experiments::judgeConfigJson());
  EXPECT_TRUE(d["judge"]["params"].empty());
}

TEST(SimDefaults, EachListedBoundIsTheRunnersJustOutsideRefusedJustInsideOpened) {
  const auto d = backend().defaults();
  int probes = 0;
  for (const std::string& policy : backend().policies()) {
    for (const auto& p : d["policies"][policy]["params"]) {
      const std::string path = p["path"];
      const Known& k = known().at(path);
      const bool integer = p["type"] == "integer";
      const double step = integer ? 1.0 : 1e-6;
      std::vector<std::pair<double, double>> bounds;  // (just outside, just inside)
      const double lo = p["min"];
      bounds.emplace_back(p["min_exclusive"] ? lo : lo - step, p["min_exclusive"] ? lo + step : lo);
      if (p.contains("max")) {
        const double hi = p["max"];
        bounds.emplace_back(p["max_exclusive"] ? hi : hi + step,
                            p["max_exclusive"] ? hi - step : hi);
      }
      for (const auto& [outside, inside] : bounds) {
        const std::string where = policy + " " + path + " = ";
        const auto refused = backendVerdict(requestWith(policy, nested(path, valueOf(outside, integer))));
        EXPECT_EQ(refused.first, 422) << where << outside;
        EXPECT_EQ(refused.second, "params." + path) << where << outside;
        EXPECT_TRUE(runnerRefuses(policy, k, outside)) << where << outside << ": the runner takes it";
        const auto opened = backendVerdict(requestWith(policy, nested(path, valueOf(inside, integer))));
        EXPECT_EQ(opened.first, 0) << where << inside << ": " << opened.second;
        probes += 2;
      }
    }
  }
  EXPECT_EQ(probes, 3 * 8 + 3 * 12);  // 3 policies with 2 two-sided parameters, 3 with 2 more one-sided
}

TEST(SimDefaults, UnknownOrMistypedOverridesAre400NamingTheField) {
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
           Case{"actpermoma", "{}", R"({"lift_m": 0.1})", 422, "judge.lift_m"},
           Case{"actpermoma", "{}", R"({"gentleness": 1})", 400, "judge.gentleness"},
       }) {
    server::EpisodeRequest r = requestWith(c.policy, nlohmann::json::parse(c.params));
    r.judge = nlohmann::json::parse(c.judge);
    const auto verdict = backendVerdict(r);
    EXPECT_EQ(verdict.first, c.status) << c.params << " " << c.judge;
    EXPECT_EQ(verdict.second, c.field) << c.params << " " << c.judge;
  }
  // Empty nested objects override nothing.
  EXPECT_EQ(backendVerdict(requestWith("naive", nlohmann::json::parse(R"({"perception": {}})"))).first, 0);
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
