#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "apm/experiments/episode_json.hpp"

namespace apm::experiments {
namespace {

using nlohmann::json;

EpisodeResult sample() {
  EpisodeResult r;
  r.spec.policy = "breyer";
  r.spec.scene_kind = sim::SceneKind::ComplexHard;
  r.spec.seed = std::numeric_limits<std::uint64_t>::max();  // beyond int64: must survive
  r.spec.overrides.quality_threshold = 0.1 + 0.2;
  r.spec.overrides.stable_window = 5;
  r.outcome = EpisodeOutcome::NoArmPlan;
  r.detail = "ompl: timeout \"1.0 s\"\nsecond line";
  r.views = 17;
  r.base_distance_m = 4.5678901234567;
  r.steps = 21;
  r.spec.criterion = SuccessCriterion::Physical;
  r.attempts = {{3, 0.81, EpisodeOutcome::Success, "fingers 0.03 m apart", EpisodeOutcome::Collided,
                 "palm vs \"object 1\""},
                {20, 0.93, EpisodeOutcome::NoIk, "no IK", EpisodeOutcome::NoArmPlan, "timeout"}};
  r.plan_ms_mean = 81.25;
  r.plan_ms_max = 190.0;
  r.wall_s = 33.3;
  r.config_json = R"({"policy":{"ig_weight":0.2}})";
  return r;
}

// The message of what `f` throws (std::invalid_argument), or "" if it does not throw.
template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EpisodeJson, ResultRoundTripsExactly) {
  const EpisodeResult r = sample();
  const json j = toJson(r);
  EXPECT_EQ(j.at("outcome"), "no_arm_plan");
  EXPECT_EQ(j.at("spec").at("scene_kind"), "complex_hard");
  EXPECT_FALSE(j.at("spec").at("overrides").contains("ig_weight"));  // unset stays unset
  EXPECT_EQ(episodeResultFromJson(j), r);
  // Through text as well (number types change from integer to unsigned when parsed).
  EXPECT_EQ(episodeResultFromJson(json::parse(j.dump())), r);
}

TEST(EpisodeJson, SpecRoundTripsAndOverridesAreOptional) {
  EpisodeSpec s;
  s.policy = "actpermoma_no_weights";
  s.seed = 12;
  s.overrides.momentum = 0.0;
  EXPECT_EQ(episodeSpecFromJson(toJson(s)), s);
  s.preset = Preset::Robot;
  s.overrides.max_views = 40;
  s.overrides.grasp_rule = GraspRule::ActPerMoMaSideOnly;
  s.overrides.baseline_arms = BaselineArms::Ranked;
  s.overrides.exec_check = false;
  s.overrides.grasp_choice = core::GraspChoice::BestQualityReachable;
  s.overrides.table_check = true;
  EXPECT_EQ(toJson(s).at("overrides").at("grasp_choice"), "best_quality_reachable");
  EXPECT_EQ(toJson(s).at("preset"), "robot");
  EXPECT_EQ(toJson(s).at("overrides").at("grasp_rule"), "actpermoma_side_only");
  EXPECT_EQ(episodeSpecFromJson(toJson(s)), s);
  EXPECT_EQ(episodeSpecFromJson(json::parse(toJson(s).dump())), s);
  const EpisodeSpec plain =
      episodeSpecFromJson(json::parse(R"({"policy":"naive","scene_kind":"simple","seed":3})"));
  EXPECT_EQ(plain.policy, "naive");
  EXPECT_EQ(plain.seed, 3U);
  EXPECT_EQ(plain.overrides, PolicyOverrides{});
}

TEST(EpisodeJson, MalformedInputNamesTheField) {
  const json good = toJson(sample());
  auto with = [&good](const std::string& pointer, const json& value) {
    json j = good;
    j[json::json_pointer(pointer)] = value;
    return j;
  };
  struct Case {
    json j;
    std::string expect;
  };
  json missing = good;
  missing.erase("views");
  json unknown = good;
  unknown["view"] = 3;
  json unknown_override = good;
  unknown_override["spec"]["overrides"]["qualty_threshold"] = 0.5;
  const Case cases[] = {
      {unknown, "EpisodeResult.view: unknown field"},
      {unknown_override, "EpisodeResult.spec.overrides.qualty_threshold: unknown field"},
      {missing, "EpisodeResult.views: missing field"},
      {with("/views", "17"), "EpisodeResult.views: expected an integer"},
      {with("/views", 17.5), "EpisodeResult.views: expected an integer"},
      {with("/views", 1LL << 40), "EpisodeResult.views: out of range"},
      {with("/wall_s", "fast"), "EpisodeResult.wall_s: expected a number"},
      {with("/detail", 3), "EpisodeResult.detail: expected a string"},
      {with("/outcome", "exploded"), "EpisodeResult.outcome: unknown episode outcome 'exploded'"},
      {with("/spec/policy", "vgn"), "EpisodeResult.spec.policy: unknown policy 'vgn'"},
      {with("/spec/scene_kind", "kitchen"), "EpisodeResult.spec.scene_kind: unknown scene kind 'kitchen'"},
      {with("/spec/seed", -1), "EpisodeResult.spec.seed: expected a non-negative integer"},
      {with("/spec/seed", 1.5), "EpisodeResult.spec.seed: expected a non-negative integer"},
      {with("/spec/overrides/stable_window", 2.5), "EpisodeResult.spec.overrides.stable_window: expected an integer"},
      {with("/spec/overrides/quality_threshold", 2.0), "EpisodeResult.spec.overrides.quality_threshold: must lie in [0, 1]"},
      {with("/attempts", 3), "EpisodeResult.attempts: expected an array"},
      {with("/attempts/0/physical", "exploded"), "EpisodeResult.attempts[0].physical: unknown episode outcome 'exploded'"},
      {with("/attempts/1/step", 99), "EpisodeResult.attempts[1].step: must be in [0, steps)"},
      {with("/spec/criterion", "lenient"), "EpisodeResult.spec.criterion: unknown success criterion 'lenient'"},
      {with("/spec/preset", "paper"), "EpisodeResult.spec.preset: unknown preset 'paper'"},
      {with("/spec/overrides/grasp_rule", "top"), "EpisodeResult.spec.overrides.grasp_rule: unknown grasp rule 'top'"},
      {with("/spec/overrides/baseline_arms", 1), "EpisodeResult.spec.overrides.baseline_arms: expected a string"},
      {with("/spec/overrides/exec_check", "on"), "EpisodeResult.spec.overrides.exec_check: expected"},
      {with("/spec/overrides/max_views", 0), "EpisodeResult.spec.overrides.max_views: must be in [1, 1000]"},
      {with("/spec", json::array()), "EpisodeResult.spec: expected a JSON object"},
      {json::array(), "EpisodeResult: expected a JSON object"},
  };
  for (const Case& c : cases) {
    const std::string err = errorOf([&] { (void)episodeResultFromJson(c.j); });
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got '" << err << "', want '" << c.expect << "'";
  }
}

TEST(EpisodeJson, WritingAnInvalidRecordIsAnError) {
  EpisodeResult r = sample();
  r.plan_ms_mean = std::numeric_limits<double>::quiet_NaN();  // JSON would write null
  EXPECT_NE(errorOf([&] { (void)toJson(r); }).find("plan_ms_mean"), std::string::npos);
  EpisodeSpec s;
  s.policy = "nope";
  EXPECT_NE(errorOf([&] { (void)toJson(s); }).find("policy"), std::string::npos);
}

}  // namespace
}  // namespace apm::experiments
