// Each baseline's grasp and abort rule, and ActPerMoMa's top-grasp filter, on small constructed
// situations: the analytic table scene of test_policy_core, with a grasp detector that returns a
// fixed list (so whether a grasp exists is the test's choice, not the detector's).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "analytic_depth.hpp"
#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/core/top_grasp_filter.hpp"

namespace apm::core {
namespace {

// Test double: the same grasps at every step.
class FixedGrasps final : public GraspDetector {
 public:
  explicit FixedGrasps(std::vector<Grasp> grasps) : grasps_(std::move(grasps)) {}
  std::vector<Grasp> detect(const TsdfVolume&, const Aabb&) const override { return grasps_; }

 private:
  std::vector<Grasp> grasps_;
};

const Eigen::Vector3d kTarget_W{2.0, 0.0, 0.81};

// A grasp at the target approaching along `approach_W`, closing along world y.
Grasp graspApproaching(const Eigen::Vector3d& approach_W, double quality = 0.9) {
  const Eigen::Vector3d z = approach_W.normalized();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  Grasp g;
  g.T_W_G.linear().col(0) = y.cross(z);
  g.T_W_G.linear().col(1) = y;
  g.T_W_G.linear().col(2) = z;
  g.T_W_G.translation() = kTarget_W;
  g.quality = quality;
  g.voxel = {20, 20, 20};
  return g;
}
const Grasp kSideGrasp = graspApproaching({1.0, 0.0, 0.0});   // horizontal, from the robot's side
const Grasp kTopGrasp = graspApproaching({0.0, 0.0, -1.0});   // straight down

std::shared_ptr<const GraspDetector> detecting(std::vector<Grasp> grasps) {
  return std::make_shared<FixedGrasps>(std::move(grasps));
}

struct Scene {
  test::AnalyticScene scene;
  Aabb target{{1.95, -0.05, 0.75}, {2.05, 0.05, 0.87}};
  Scene() {
    scene.floor = true;
    scene.boxes.push_back({{1.6, -0.4, 0.0}, {2.4, 0.4, 0.75}});       // table
    scene.boxes.push_back({{1.97, -0.03, 0.75}, {2.03, 0.03, 0.85}});  // object
  }
  Observation observe(const Pose2& base) const {
    Observation o;
    o.base = base;
    o.intrinsics = test::intrinsics320();
    o.T_W_C = lookAtCameraPose({base.x_m, base.y_m, 1.2}, target.center());
    o.depth = scene.render(o.intrinsics, o.T_W_C);
    return o;
  }
};

// The base distance_m from the target at `azimuth_rad` around it, facing it.
Pose2 around(double distance_m, double azimuth_rad) {
  const Eigen::Vector2d p =
      kTarget_W.head<2>() + distance_m * Eigen::Vector2d(std::cos(azimuth_rad), std::sin(azimuth_rad));
  return {p.x(), p.y(), azimuth_rad + std::numbers::pi};
}

TEST(TopGraspFilter, TopMeansWithinTheAngleOfStraightDown) {
  const double quarter = std::numbers::pi / 4.0;
  const auto tilted_from_down = [](double angle_rad) {
    return graspApproaching({std::sin(angle_rad), 0.0, -std::cos(angle_rad)});
  };
  EXPECT_TRUE(isTopGrasp(kTopGrasp, quarter));
  EXPECT_TRUE(isTopGrasp(tilted_from_down(quarter - 0.01), quarter));
  EXPECT_FALSE(isTopGrasp(tilted_from_down(quarter + 0.01), quarter));
  EXPECT_FALSE(isTopGrasp(kSideGrasp, quarter));
  EXPECT_FALSE(isTopGrasp(kTopGrasp, 0.0));  // 0 keeps every grasp
}

TEST(TopGraspFilter, DropsTopGraspsAndKeepsTheOrder) {
  Grasp side_a = kSideGrasp, side_b = kSideGrasp;
  side_a.quality = 0.9;
  side_b.quality = 0.8;
  const std::vector<Grasp> out =
      withoutTopGrasps({kTopGrasp, side_a, kTopGrasp, side_b}, std::numbers::pi / 4.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].quality, 0.9);
  EXPECT_EQ(out[1].quality, 0.8);
  EXPECT_EQ(withoutTopGrasps({kTopGrasp, side_a}, 0.0).size(), 2u);  // 0 keeps every grasp
}

TEST(BaselineRules, ThePerceptionsTopGraspAngleDropsTopGraspsForEveryPolicy) {
  const Scene s;
  const Pose2 base = around(0.8, std::numbers::pi);
  NaivePolicy naive(s.target, detecting({kTopGrasp}));  // keeps every grasp by default
  StepSnapshot naive_snap;
  EXPECT_EQ(naive.step(s.observe(base), naive_snap).kind, DecisionKind::Grasp);
  EXPECT_EQ(naive_snap.grasps.size(), 1u);

  NaivePolicyConfig side_only_naive;
  side_only_naive.perception.top_grasp_max_angle_rad = std::numbers::pi / 4.0;
  NaivePolicy naive_side(s.target, detecting({kTopGrasp}), side_only_naive);
  EXPECT_EQ(naive_side.step(s.observe(base), naive_snap).kind, DecisionKind::Abort);
  EXPECT_TRUE(naive_snap.grasps.empty());

  ActPerMoMaConfig cfg;
  cfg.ig_only = true;  // grasps the best stable grasp in grasp mode, no reachability needed
  cfg.grasp_mode_min_coverage_rad = 0.0;
  ActPerMoMaPolicy any(s.target, nullptr, detecting({kTopGrasp}), cfg);
  StepSnapshot snap;
  EXPECT_EQ(any.step(s.observe(base), snap).kind, DecisionKind::Grasp);

  cfg.perception.top_grasp_max_angle_rad = std::numbers::pi / 4.0;
  ActPerMoMaPolicy top_only(s.target, nullptr, detecting({kTopGrasp}), cfg);
  EXPECT_NE(top_only.step(s.observe(base), snap).kind, DecisionKind::Grasp);
  EXPECT_TRUE(snap.grasps.empty());
  EXPECT_EQ(snap.mode, GoalMode::Explore);

  ActPerMoMaPolicy side(s.target, nullptr, detecting({kTopGrasp, kSideGrasp}), cfg);
  const Decision d = side.step(s.observe(base), snap);
  ASSERT_EQ(d.kind, DecisionKind::Grasp);
  EXPECT_TRUE(d.grasp.T_W_G.isApprox(kSideGrasp.T_W_G));
  ASSERT_EQ(snap.grasps.size(), 1u);
  EXPECT_EQ(d.grasp_index, 0);
}

TEST(BaselineRules, NaiveWithinReachGraspsOrAbortsAtOnce) {
  const Scene s;
  StepSnapshot snap;
  NaivePolicy without(s.target, detecting({}));
  const Decision abort = without.step(s.observe(around(0.84, std::numbers::pi)), snap);
  EXPECT_EQ(abort.kind, DecisionKind::Abort);
  EXPECT_EQ(abort.abort_reason, AbortReason::NoGraspInReach);
  EXPECT_STREQ(toString(AbortReason::NoGraspInReach), "NoGraspInReach");

  NaivePolicy farther(s.target, detecting({}));
  EXPECT_EQ(farther.step(s.observe(around(0.9, std::numbers::pi)), snap).kind, DecisionKind::Move);

  NaivePolicy with(s.target, detecting({kSideGrasp}));
  EXPECT_EQ(with.step(s.observe(around(0.84, std::numbers::pi)), snap).kind, DecisionKind::Grasp);
}

TEST(BaselineRules, RandomGraspsOnlyAfterAQuarterPiOfAzimuth) {
  const Scene s;
  RandomPolicy policy(s.target, detecting({kSideGrasp}));
  StepSnapshot snap;
  // Within reach with a stable grasp, but one view covers no azimuth: keep exploring.
  EXPECT_EQ(policy.step(s.observe(around(0.8, std::numbers::pi)), snap).kind, DecisionKind::Move);
  EXPECT_EQ(snap.mode, GoalMode::Explore);
  // 0.7 rad further round: still short of pi/4.
  EXPECT_EQ(policy.step(s.observe(around(0.8, std::numbers::pi - 0.7)), snap).kind,
            DecisionKind::Move);
  EXPECT_NEAR(snap.covered_azimuth_rad, 0.7, 1e-9);
  // 0.9 rad covered: grasp mode, and the robot is within 0.85 m.
  const Decision d = policy.step(s.observe(around(0.8, std::numbers::pi - 0.9)), snap);
  EXPECT_EQ(snap.mode, GoalMode::Grasp);
  EXPECT_EQ(d.kind, DecisionKind::Grasp);
}

TEST(BaselineRules, BreyerGraspsWithAStableGraspWithinReach) {
  const Scene s;
  StepSnapshot snap;
  BreyerPolicy near(s.target, detecting({kSideGrasp}));
  EXPECT_EQ(near.step(s.observe(around(0.84, std::numbers::pi)), snap).kind,
            DecisionKind::Grasp);
  BreyerPolicy none(s.target, detecting({}));
  EXPECT_EQ(none.step(s.observe(around(0.84, std::numbers::pi)), snap).kind, DecisionKind::Move);
  BreyerPolicy far(s.target, detecting({kSideGrasp}));
  EXPECT_EQ(far.step(s.observe(around(1.5, std::numbers::pi)), snap).kind, DecisionKind::Move);
  EXPECT_EQ(snap.mode, GoalMode::Grasp);
}

// Breyer's base goals stand under views on a sphere of radius R + box height / 2 around the box
// centre (R = 1.0 m exploring, 0.85 m in grasp mode), at one of the two camera heights.
TEST(BaselineRules, BreyerViewsLieOnTheSphereAroundTheBox) {
  const Scene s;
  const auto expect_on_sphere = [&](const StepSnapshot& snap, double radius_m) {
    ASSERT_FALSE(snap.paths.empty());
    const Eigen::Vector3d c = s.target.center();
    for (const SnapshotPath& p : snap.paths) {
      ASSERT_EQ(p.views.size(), 2u);
      for (const SnapshotView& v : p.views)
        EXPECT_NEAR((v.T_W_C.translation() - c).norm(), radius_m, 1e-9);
      const double goal_d =
          (snap.goals[std::size_t(p.goal_index)].goal.pose_W.position() - c.head<2>()).norm();
      const double kept_d = (p.views[0].ig >= p.views[1].ig ? p.views[0] : p.views[1])
                                .T_W_C.translation().head<2>().operator-(c.head<2>()).norm();
      EXPECT_NEAR(goal_d, kept_d, 1e-9);
    }
  };
  const double half_box_m = 0.06;
  StepSnapshot snap;
  BreyerPolicy exploring(s.target, detecting({}));
  ASSERT_EQ(exploring.step(s.observe(around(2.0, std::numbers::pi)), snap).kind,
            DecisionKind::Move);
  expect_on_sphere(snap, 1.0 + half_box_m);
  BreyerPolicy grasping(s.target, detecting({kSideGrasp}));
  ASSERT_EQ(grasping.step(s.observe(around(2.0, std::numbers::pi)), snap).kind,
            DecisionKind::Move);
  expect_on_sphere(snap, 0.85 + half_box_m);
  // The chosen view is the best reachable one.
  for (const SnapshotPath& p : snap.paths)
    EXPECT_LE(p.j_ig, snap.paths[std::size_t(snap.chosen_path)].j_ig);
}

TEST(BaselineRules, BreyerAbortsOnLowGainAfterTheFirstTViews) {
  const Scene s;
  BreyerPolicyConfig cfg;
  cfg.min_gain = 1e9;  // no view can gain this much
  StepSnapshot snap;
  BreyerPolicy policy(s.target, detecting({}), cfg);
  // T = n_stab = 1: the first view is exempt.
  Decision d = policy.step(s.observe(around(2.0, std::numbers::pi)), snap);
  ASSERT_EQ(d.kind, DecisionKind::Move);
  d = policy.step(s.observe(d.next_base_W), snap);
  EXPECT_EQ(d.kind, DecisionKind::Abort);
  EXPECT_EQ(d.abort_reason, AbortReason::LowInformationGain);

  cfg.perception.stability.window_steps = 3;
  BreyerPolicy longer(s.target, detecting({}), cfg);
  Pose2 base = around(2.0, std::numbers::pi);
  for (int view = 1; view <= 3; ++view) {  // views 1-3 exempt
    d = longer.step(s.observe(base), snap);
    ASSERT_EQ(d.kind, DecisionKind::Move) << "view " << view;
    base = d.next_base_W;
  }
  d = longer.step(s.observe(base), snap);
  EXPECT_EQ(d.abort_reason, AbortReason::LowInformationGain);
}

// With the default threshold (25 voxels) Breyer explores while the rear side is unseen.
TEST(BaselineRules, BreyerKeepsExploringWhileViewsGainEnough) {
  const Scene s;
  BreyerPolicy policy(s.target, detecting({}));
  StepSnapshot snap;
  Decision d = policy.step(s.observe(around(2.0, std::numbers::pi)), snap);
  d = policy.step(s.observe(d.next_base_W), snap);
  ASSERT_EQ(d.kind, DecisionKind::Move) << toString(d.abort_reason);
  ASSERT_GE(snap.chosen_path, 0);
  EXPECT_GE(snap.paths[std::size_t(snap.chosen_path)].j_ig, 25.0);
}

}  // namespace
}  // namespace apm::core
