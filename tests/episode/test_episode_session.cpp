// An episode opened on the simulator and stepped by its owner, as the server does: the same
// episode as run(), step by step; a user's rough target; stop; per-episode configuration
// overrides (policy and judge) that reach the episode, and the ones it refuses, naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "apm/sim/scene_generator.hpp"
#include "episode_test_util.hpp"

namespace apm::experiments {
namespace {

sim::Scene sceneFor(const EpisodeSpec& spec) {
  sim::SceneGenConfig c = test::runner().config().scene;
  c.kind = spec.scene_kind;
  c.seed = spec.seed;
  return sim::generateScene(c);
}

EpisodeSpec simpleSpec() {
  EpisodeSpec spec;
  spec.policy = "actpermoma";
  spec.seed = 7;
  return spec;
}

TEST(EpisodeSession, SteppedByHandItIsTheEpisodeRunGives) {
  const EpisodeSpec spec = simpleSpec();
  const EpisodeResult whole = test::runner().run(spec);
  const auto session = test::runner().open(sceneFor(spec), spec);
  int steps = 0;
  core::StepSnapshot snap;
  while (session->step(&snap)) {
    ++steps;
    EXPECT_EQ(session->result().steps, steps);
    EXPECT_GT(snap.timings.total_ms, 0.0);
  }
  ASSERT_TRUE(session->finished());
  const EpisodeResult stepped = session->result();
  EXPECT_EQ(stepped.outcome, whole.outcome);
  EXPECT_EQ(stepped.detail, whole.detail);
  EXPECT_EQ(stepped.steps, whole.steps);
  EXPECT_EQ(stepped.base_distance_m, whole.base_distance_m);  // bit for bit
  EXPECT_EQ(stepped.attempts, whole.attempts);
  EXPECT_EQ(stepped.config_json, whole.config_json);
  EXPECT_FALSE(session->stoppedByUser());
}

TEST(EpisodeSession, StopEndsItBeforeTheNextStep) {
  const EpisodeSpec spec = simpleSpec();
  const auto session = test::runner().open(sceneFor(spec), spec);
  ASSERT_TRUE(session->step());
  session->stop();
  EXPECT_FALSE(session->step());
  EXPECT_TRUE(session->finished());
  EXPECT_TRUE(session->stoppedByUser());
  EXPECT_EQ(session->result().steps, 1);
  EXPECT_EQ(session->result().outcome, EpisodeOutcome::Abort);
  EXPECT_EQ(session->result().detail, "stopped after 1 steps");
}

TEST(EpisodeSession, AUserRoughTargetReplacesTheScenes) {
  const EpisodeSpec spec = simpleSpec();
  const sim::Scene scene = sceneFor(spec);
  core::Aabb picked = scene.target_rough_box;
  picked.min_m.x() += 0.02;
  picked.max_m.x() += 0.02;
  const auto session = test::runner().open(scene, spec, picked);
  EXPECT_EQ(session->roughTarget().min_m, picked.min_m);
  core::StepSnapshot snap;
  ASSERT_TRUE(session->step(&snap));
  // The robot starts 2 m from the picked box's centre (the scene's is 2 cm away from it).
  EXPECT_NEAR((snap.base_W.position() - picked.center().head<2>()).norm(), 2.0, 1e-9);
  EXPECT_GT(std::abs((snap.base_W.position() - scene.target_rough_box.center().head<2>()).norm() - 2.0),
            1e-4);

  core::Aabb inverted = picked;
  std::swap(inverted.min_m, inverted.max_m);
  EXPECT_THROW((void)test::runner().open(scene, spec, inverted), std::invalid_argument);
  core::Aabb nan = picked;
  nan.min_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)test::runner().open(scene, spec, nan), std::invalid_argument);
}

nlohmann::json configOf(const EpisodeResult& r) { return nlohmann::json::parse(r.config_json); }

// Steps until the first grasp attempt (or the end).
EpisodeResult untilFirstAttempt(EpisodeSession& session) {
  while (session.result().attempts.empty() && session.step()) {
  }
  return session.result();
}

TEST(EpisodeSession, APolicyOverrideOfAnyFieldReachesThePolicyAndTheViewBudget) {
  const EpisodeSpec spec = simpleSpec();
  const EpisodeResult whole = test::runner().run(spec);
  ASSERT_GT(whole.steps, 3) << "the default episode must outlast the budget below";
  EpisodeConfigOverrides overrides;
  overrides.policy = {{"max_views", 3}, {"ig", {{"march_step_voxels", 1.5}}}};
  const auto session = test::runner().open(sceneFor(spec), spec, std::nullopt, overrides);
  session->runToEnd();
  const EpisodeResult r = session->result();
  const auto config = configOf(r);
  EXPECT_EQ(config["policy"]["max_views"], 3);
  EXPECT_EQ(config["policy"]["ig"]["march_step_voxels"], 1.5);
  EXPECT_EQ(config["runner"]["max_views"], 3);
  // Everything else as the default episode ran it.
  auto rest = config["policy"];
  auto whole_policy = configOf(whole)["policy"];
  rest.erase("max_views");
  rest["ig"].erase("march_step_voxels");
  whole_policy.erase("max_views");
  whole_policy["ig"].erase("march_step_voxels");
  EXPECT_EQ(rest, whole_policy);
  EXPECT_LE(r.steps, 3);
  EXPECT_LE(r.views, 3);
  // The policy counts its views against the same budget as the loop; either may end it.
  if (r.attempts.empty()) {
    EXPECT_EQ(r.outcome, EpisodeOutcome::Abort);
    EXPECT_TRUE(r.detail == "policy aborted: ViewBudget" || r.detail == "view budget of 3 spent")
        << r.detail;
  }
}

TEST(EpisodeSession, AJudgeOverrideReachesTheJudge) {
  const EpisodeSpec spec = simpleSpec();
  const auto plain = test::runner().open(sceneFor(spec), spec);
  const EpisodeResult before = untilFirstAttempt(*plain);
  ASSERT_FALSE(before.attempts.empty());
  ASSERT_EQ(before.attempts[0].reference, EpisodeOutcome::Success) << before.attempts[0].reference_detail;

  // Wider than the gripper opens: the reference criterion can no longer succeed.
  EpisodeConfigOverrides overrides;
  overrides.judge = {{"reference_min_opening_m", 0.09}, {"lift_m", 0.08}};
  const auto strict = test::runner().open(sceneFor(spec), spec, std::nullopt, overrides);
  const EpisodeResult after = untilFirstAttempt(*strict);
  ASSERT_FALSE(after.attempts.empty());
  const auto judge = configOf(after)["grasp_execution"]["judge"];
  EXPECT_EQ(judge["reference_min_opening_m"], 0.09);
  EXPECT_EQ(judge["lift_m"], 0.08);
  EXPECT_EQ(configOf(after)["policy"], configOf(before)["policy"]);
  // The same grasp, judged by the overridden rule.
  EXPECT_EQ(after.attempts[0].step, before.attempts[0].step);
  EXPECT_EQ(after.attempts[0].quality, before.attempts[0].quality);
  EXPECT_NE(after.attempts[0].reference, EpisodeOutcome::Success);
  const std::string& detail = after.attempts[0].reference_detail;
  EXPECT_NE(detail.find("after lifting 0.0800 m"), std::string::npos) << detail;
  EXPECT_NE(detail.find("not above 0.0900 m"), std::string::npos) << detail;
}

// Overriding a setting with the value it has changes nothing, bit for bit.
TEST(EpisodeSession, OverridesWithTheValuesItRunsWithGiveTheSameEpisode) {
  const EpisodeSpec spec = simpleSpec();
  const EpisodeResult whole = test::runner().run(spec);
  EpisodeConfigOverrides same;
  same.policy = {{"max_views", 30}, {"astar", {{"max_time_per_goal_s", 0.0}}},
                 {"ig", {{"num_threads", 1}}}};
  same.judge = {{"lift_m", 0.05}};
  const auto session = test::runner().open(sceneFor(spec), spec, std::nullopt, same);
  session->runToEnd();
  const EpisodeResult r = session->result();
  EXPECT_EQ(r.outcome, whole.outcome);
  EXPECT_EQ(r.steps, whole.steps);
  EXPECT_EQ(r.base_distance_m, whole.base_distance_m);
  EXPECT_EQ(r.attempts, whole.attempts);
  EXPECT_EQ(r.config_json, whole.config_json);
}

// The field the runner names, or "" when it opens.
std::string refusedField(const EpisodeSpec& spec, const EpisodeConfigOverrides& o,
                         std::string* message = nullptr) {
  try {
    (void)test::runner().open(sceneFor(spec), spec, std::nullopt, o);
    return "";
  } catch (const OverrideError& e) {
    if (message) *message = e.what();
    return e.field();
  }
}

TEST(EpisodeSession, OverridesItCannotTakeNameTheirField) {
  EpisodeSpec spec = simpleSpec();
  const auto policy = [](const nlohmann::json& j) {
    EpisodeConfigOverrides o;
    o.policy = j;
    return o;
  };
  const auto judge = [](const nlohmann::json& j) {
    EpisodeConfigOverrides o;
    o.judge = j;
    return o;
  };
  std::string message;
  EXPECT_EQ(refusedField(spec, policy({{"astar", {{"max_time_per_goal_s", 0.03}}}}), &message),
            "params.astar.max_time_per_goal_s");
  EXPECT_NE(message.find("fixed so that the same seed gives the same episode"), std::string::npos)
      << message;
  EXPECT_EQ(refusedField(spec, policy({{"ig", {{"num_threads", 4}}}})), "params.ig.num_threads");
  EXPECT_EQ(refusedField(spec, policy({{"ig_only", true}})), "params.ig_only");
  EXPECT_EQ(refusedField(spec, policy({{"ig", {{"march_step_voxels", 9.0}}}})),
            "params.ig.march_step_voxels");
  EXPECT_EQ(refusedField(spec, policy({{"max_views", 1001}})), "params.max_views");
  EXPECT_EQ(refusedField(spec, policy({{"max_views", 0}})), "params.max_views");
  EXPECT_EQ(refusedField(spec, policy({{"perception", {{"tsdf", {{"resolution", 1}}}}}})),
            "params.perception.tsdf.resolution");
  EXPECT_EQ(refusedField(spec, policy({{"grasp_detector", {{"quality_threshold", 1.5}}}})),
            "params.grasp_detector.quality_threshold");
  EXPECT_EQ(refusedField(spec, policy({{"ig", {{"march_steps", 1.0}}}})), "params.ig.march_steps");
  EXPECT_EQ(refusedField(spec, policy({{"max_views", "many"}})), "params.max_views");
  EXPECT_EQ(refusedField(spec, policy({{"astar", 5}})), "params.astar");
  EXPECT_EQ(refusedField(spec, policy(nlohmann::json::array({1}))), "params");
  EXPECT_EQ(refusedField(spec, judge("loose")), "judge");
  EXPECT_EQ(refusedField(spec, judge({{"lift_m", -0.01}})), "judge.lift_m");
  EXPECT_EQ(refusedField(spec, judge({{"dynamic_friction", 0.9}})), "judge.dynamic_friction");
  EXPECT_EQ(refusedField(spec, judge({{"gentleness", 1.0}})), "judge.gentleness");
  EXPECT_EQ(refusedField(spec, judge({{"solver_iterations", 2.5}})), "judge.solver_iterations");
  spec.policy = "random";
  EXPECT_EQ(refusedField(spec, policy({{"seed", 5}})), "params.seed");
  EXPECT_EQ(refusedField(spec, policy({{"max_views", 0}})), "params.max_views");
  spec.policy = "naive";
  EXPECT_EQ(refusedField(spec, policy({{"max_views", 0}})), "params.max_views");
  EXPECT_EQ(refusedField(spec, policy({{"approach_radius_m", 0.6}})), "");
}

}  // namespace
}  // namespace apm::experiments
