// One ActPerMoMa step (and each baseline's) on a frame rendered from the complex scene (seed 1):
// the decision, a populated snapshot, eq. (1)'s argmax, and identical decisions on a rerun.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm {
namespace {

// Test double: R = 1 when the grasp lies 0.45-0.85 m from the base in xy and in front of it.
class AnalyticReach final : public core::ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d& T_W_G, const core::Pose2& base) const override {
    const Eigen::Vector3d p_B = base.toIsometry().inverse() * T_W_G.translation();
    const double d = p_B.head<2>().norm();
    return (p_B.x() > 0.0 && d >= 0.45 && d <= 0.85) ? 1.0 : 0.0;
  }
};

constexpr double kCameraHeight_m = 1.2;

// The rendered complex scene and a camera that follows the base.
struct World {
  sim::Scene scene;
  core::CameraConfig camera;
  std::unique_ptr<sim::DepthRenderer> renderer;

  World() {
    sim::SceneGenConfig cfg;
    cfg.kind = sim::SceneKind::Complex;
    cfg.seed = 1;
    scene = sim::generateScene(cfg);
    renderer = std::make_unique<sim::DepthRenderer>(camera);
    renderer->setScene(sim::sceneWorldMesh(scene));
  }
  [[nodiscard]] const core::Aabb& target() const { return scene.target_rough_box; }

  core::Observation observe(const core::Pose2& base) const {
    core::Observation obs;
    obs.base = base;
    const Eigen::Vector3d eye(base.x_m, base.y_m, kCameraHeight_m);
    obs.T_W_C = core::lookAtCameraPose(eye, target().center());
    obs.depth = renderer->render(obs.T_W_C);
    obs.intrinsics = camera.intrinsics;
    return obs;
  }
  [[nodiscard]] core::Pose2 start() const {
    core::Pose2 p = scene.robot_start;
    const Eigen::Vector2d d = target().center().head<2>() - p.position();
    p.yaw_rad = std::atan2(d.y(), d.x());
    return p;
  }
};

World& world() {
  static World w;
  return w;
}

core::ActPerMoMaConfig deterministicConfig() {
  core::ActPerMoMaConfig cfg;
  cfg.astar.max_time_per_goal_s = 0.0;  // no wall-clock budget: bit-for-bit reruns
  return cfg;
}

void expectValidMove(const core::Decision& d, const core::Pose2& from, const core::Aabb& target) {
  ASSERT_EQ(d.kind, core::DecisionKind::Move) << core::toString(d.abort_reason);
  EXPECT_LE((d.next_base_W.position() - from.position()).norm(), 0.3 + 1e-9);
  const Eigen::Vector2d to_target = target.center().head<2>() - d.next_base_W.position();
  EXPECT_NEAR(core::wrapAngle(d.next_base_W.yaw_rad - std::atan2(to_target.y(), to_target.x())),
              0.0, 1e-9);
  EXPECT_TRUE(d.look_at_W.isApprox(target.center()));
}

TEST(PolicyStep, ActPerMoMaFirstStepMovesWithPopulatedSnapshot) {
  World& w = world();
  core::ActPerMoMaPolicy policy(w.target(), std::make_shared<AnalyticReach>(), nullptr,
                                deterministicConfig());
  core::StepSnapshot snap;
  const core::Pose2 base = w.start();
  const core::Decision d = policy.step(w.observe(base), snap);
  expectValidMove(d, base, w.target());

  EXPECT_EQ(snap.step_index, 0);
  EXPECT_EQ(snap.mode, core::GoalMode::Explore);
  ASSERT_EQ(snap.goals.size(), 18u);
  ASSERT_GE(snap.paths.size(), 3u);
  int views_with_gain = 0;
  for (const auto& p : snap.paths) {
    EXPECT_FALSE(p.points_W.empty());
    EXPECT_GT(p.length_m, 0.0);
    EXPECT_FALSE(p.views.empty());
    EXPECT_EQ(snap.goals[static_cast<std::size_t>(p.goal_index)].path_status,
              core::PathStatus::Solved);
    for (const auto& v : p.views) views_with_gain += v.ig > 0.0 ? 1 : 0;
    EXPECT_DOUBLE_EQ(p.utility, 0.2 * p.j_ig + p.j_exec);
  }
  EXPECT_GT(views_with_gain, 0);
  EXPECT_EQ(snap.decision.kind, d.kind);

  // First step: no momentum yet, so tau* is eq. (1)'s argmax.
  ASSERT_GE(snap.chosen_path, 0);
  for (const auto& p : snap.paths)
    EXPECT_LE(p.utility, snap.paths[static_cast<std::size_t>(snap.chosen_path)].utility);

  const auto& t = snap.timings;
  for (double ms : {t.integrate_ms, t.detect_ms, t.goals_ms, t.astar_ms, t.ig_ms, t.total_ms})
    EXPECT_GT(ms, 0.0);
  EXPECT_GE(t.total_ms + 1e-6,
            t.integrate_ms + t.detect_ms + t.goals_ms + t.astar_ms + t.ig_ms + t.reach_ms);
  std::cout << "[ step ] integrate " << t.integrate_ms << " ms, detect " << t.detect_ms
            << " ms, goals " << t.goals_ms << " ms, astar " << t.astar_ms << " ms, ig " << t.ig_ms
            << " ms, reach " << t.reach_ms << " ms, total " << t.total_ms << " ms; paths "
            << snap.paths.size() << ", grasps " << snap.grasps.size() << "\n";
}

struct Trace {
  std::vector<core::Decision> decisions;
  std::vector<int> chosen;
  std::vector<std::vector<double>> utilities;
};

template <class MakePolicy>
Trace runSteps(const MakePolicy& make, int steps) {
  World& w = world();
  auto policy = make();
  Trace trace;
  core::Pose2 base = w.start();
  for (int s = 0; s < steps; ++s) {
    core::StepSnapshot snap;
    const core::Decision d = policy->step(w.observe(base), snap);
    trace.decisions.push_back(d);
    trace.chosen.push_back(snap.chosen_path);
    std::vector<double> u;
    for (const auto& p : snap.paths) u.push_back(p.utility);
    trace.utilities.push_back(u);
    if (d.kind != core::DecisionKind::Move) break;
    base = d.next_base_W;
  }
  return trace;
}

void expectSameTrace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    EXPECT_EQ(a.decisions[i].kind, b.decisions[i].kind) << "step " << i;
    EXPECT_EQ(a.decisions[i].next_base_W, b.decisions[i].next_base_W) << "step " << i;
    EXPECT_EQ(a.decisions[i].grasp_index, b.decisions[i].grasp_index) << "step " << i;
    EXPECT_EQ(a.chosen[i], b.chosen[i]) << "step " << i;
    EXPECT_EQ(a.utilities[i], b.utilities[i]) << "step " << i;
  }
}

TEST(PolicyStep, ActPerMoMaSameInputsSameDecisionsOverFiveSteps) {
  const auto make = [] {
    return std::make_unique<core::ActPerMoMaPolicy>(
        world().target(), std::make_shared<AnalyticReach>(), nullptr, deterministicConfig());
  };
  const Trace a = runSteps(make, 5);
  const Trace b = runSteps(make, 5);
  ASSERT_EQ(a.decisions.size(), 5u);
  expectSameTrace(a, b);
  // reset() brings a used policy back to the same start.
  auto p = make();
  core::StepSnapshot snap;
  (void)p->step(world().observe(world().start()), snap);
  p->reset();
  const core::Decision again = p->step(world().observe(world().start()), snap);
  EXPECT_EQ(again.next_base_W, a.decisions.front().next_base_W);
  EXPECT_EQ(snap.step_index, 0);
}

TEST(PolicyStep, AblationsAndBaselinesReturnValidDecisions) {
  World& w = world();
  const auto reach = std::make_shared<AnalyticReach>();
  std::vector<std::unique_ptr<core::Policy>> policies;
  core::ActPerMoMaConfig ig_only = deterministicConfig();
  ig_only.ig_only = true;
  core::ActPerMoMaConfig no_weights = deterministicConfig();
  no_weights.no_weights = true;
  policies.push_back(std::make_unique<core::ActPerMoMaPolicy>(w.target(), reach, nullptr, ig_only));
  policies.push_back(
      std::make_unique<core::ActPerMoMaPolicy>(w.target(), reach, nullptr, no_weights));
  policies.push_back(std::make_unique<core::NaivePolicy>(w.target()));
  core::RandomPolicyConfig rc;
  rc.seed = 7;
  policies.push_back(std::make_unique<core::RandomPolicy>(w.target(), nullptr, rc));
  policies.push_back(std::make_unique<core::BreyerPolicy>(w.target()));
  for (auto& policy : policies) {
    SCOPED_TRACE(policy->name());
    core::StepSnapshot snap;
    const core::Pose2 base = w.start();
    const core::Decision d = policy->step(w.observe(base), snap);
    expectValidMove(d, base, w.target());
    EXPECT_EQ(snap.goals.size(), 18u);
    EXPECT_GE(snap.chosen_path, 0);
    EXPECT_GT(snap.timings.total_ms, 0.0);
  }
  // Random: the seed fixes the choices.
  const auto make_random = [] {
    core::RandomPolicyConfig c;
    c.seed = 11;
    c.astar.max_time_per_goal_s = 0.0;
    return std::make_unique<core::RandomPolicy>(world().target(), nullptr, c);
  };
  expectSameTrace(runSteps(make_random, 4), runSteps(make_random, 4));
  // Breyer: the chosen view is the best single view.
  core::BreyerPolicy breyer(w.target());
  core::StepSnapshot snap;
  (void)breyer.step(w.observe(w.start()), snap);
  ASSERT_GE(snap.chosen_path, 0);
  for (const auto& p : snap.paths)
    EXPECT_LE(p.j_ig, snap.paths[static_cast<std::size_t>(snap.chosen_path)].j_ig);
}


// The policy's per-view pixel step (PixelStepRule::PerView) against the reference's fixed-range
// step (FixedRange) and a dense pattern (0.25 px, the count the ray pattern samples), in the
// rendered complex scene after the policy's first and fourth step:
//  - on the reference's own views (its sphere, radius min_z_dist + half the box height) the two
//    rules give the same step, so the counts are identical;
//  - on the policy's path views (nearer) PerView samples each view like the reference samples its
//    sphere views: its share of the dense count is within 0.15 of the reference's share there,
//    and its counts are 65-100% of FixedRange's (which over-samples near views).
TEST(PolicyStep, PerViewPixelStepKeepsTheReferenceSamplingOnTheSceneViews) {
  World& w = world();
  core::ActPerMoMaPolicy policy(w.target(), std::make_shared<AnalyticReach>(), nullptr,
                                deterministicConfig());
  ASSERT_EQ(policy.config().ig.pixel_step_rule, core::PixelStepRule::PerView);
  core::InformationGainConfig fixed = policy.config().ig;
  fixed.pixel_step_rule = core::PixelStepRule::FixedRange;
  core::InformationGainConfig dense = fixed;
  dense.pixel_step_px = 0.25;
  const Eigen::Vector3d c = w.target().center();
  const double r = 0.5 * w.target().size().z() + fixed.pixel_step_range_m;
  std::vector<Eigen::Isometry3d> sphere;
  for (const double h : {1.08, 1.42})
    for (int k = 0; k < 18; ++k) {
      const double phi = k * std::numbers::pi / 9.0, dz = h - c.z();
      const double rho = std::sqrt(r * r - dz * dz);
      sphere.push_back(core::lookAtCameraPose(
          c + Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), dz), c));
    }
  const auto sum = [](const std::vector<std::int64_t>& v) {
    double s = 0.0;
    for (const auto x : v) s += static_cast<double>(x);
    return s;
  };
  core::Pose2 base = w.start();
  for (int s = 0; s < 4; ++s) {
    core::StepSnapshot snap;
    const core::Observation obs = w.observe(base);
    const core::Decision d = policy.step(obs, snap);
    ASSERT_EQ(d.kind, core::DecisionKind::Move);
    base = d.next_base_W;
    if (s != 0 && s != 3) continue;
    SCOPED_TRACE("step " + std::to_string(s));
    const core::TsdfVolume& tsdf = policy.perception().tsdf();
    const core::RearSideInformationGain ig_fixed(tsdf, w.target(), fixed);
    const core::RearSideInformationGain ig_per(tsdf, w.target(), policy.config().ig);
    const core::RearSideInformationGain ig_dense(tsdf, w.target(), dense);

    const auto sphere_fixed = ig_fixed.gains(sphere, obs.intrinsics);
    EXPECT_EQ(ig_per.gains(sphere, obs.intrinsics), sphere_fixed);
    const double sphere_share = sum(sphere_fixed) / sum(ig_dense.gains(sphere, obs.intrinsics, 2));

    std::vector<Eigen::Isometry3d> views, sub;
    for (const auto& p : snap.paths)
      for (const auto& v : p.views) views.push_back(v.T_W_C);
    ASSERT_GT(views.size(), 50u);
    for (std::size_t n = 0; n < views.size(); n += 7) sub.push_back(views[n]);
    const double per = sum(ig_per.gains(views, obs.intrinsics));
    const double ref = sum(ig_fixed.gains(views, obs.intrinsics));
    EXPECT_GE(per, 0.65 * ref);
    EXPECT_LE(per, ref);
    const double path_share =
        sum(ig_per.gains(sub, obs.intrinsics)) / sum(ig_dense.gains(sub, obs.intrinsics, 2));
    EXPECT_NEAR(path_share, sphere_share, 0.15);
    std::cout << "[ ig ] step " << s << ": path views PerView/FixedRange " << per / ref
              << "; share of the dense count: PerView on path views " << path_share
              << ", reference on its sphere " << sphere_share << "\n";
  }
}

}  // namespace
}  // namespace apm
