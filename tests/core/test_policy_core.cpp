// Policies on analytic frames (a box on a box "table", the floor): decisions, the view budget,
// the snapshot contract, and the shared step helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "analytic_depth.hpp"
#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/policy_steps.hpp"
#include "apm/core/random_policy.hpp"

namespace apm::core {
namespace {

// R = 1 within 0.45-0.85 m in front of the base.
class FrontReach final : public ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d& T_W_G, const Pose2& base) const override {
    const Eigen::Vector3d p_B = base.toIsometry().inverse() * T_W_G.translation();
    const double d = p_B.head<2>().norm();
    return (p_B.x() > 0.0 && d >= 0.45 && d <= 0.85) ? 1.0 : 0.0;
  }
};

struct Fixture {
  test::AnalyticScene scene;
  Aabb target{{1.95, -0.05, 0.75}, {2.05, 0.05, 0.87}};
  Fixture() {
    scene.floor = true;
    scene.boxes.push_back({{1.6, -0.4, 0.0}, {2.4, 0.4, 0.75}});  // table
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

TEST(PolicySteps, MoveAlongStepsAtMostMaxStepFacingTarget) {
  OccupancyGrid grid(20, 20, 0.1, {0.0, 0.0}, CellState::Free);
  std::vector<Eigen::Vector2i> cells;
  for (int i = 0; i <= 10; ++i) cells.emplace_back(i, 0);
  const GridPath path = makeGridPath(cells, grid);
  const Decision d = moveAlong(path, Pose2{0.05, 0.05, 0.0}, {1.0, 1.0, 0.8}, BaseMotionConfig{});
  EXPECT_EQ(d.kind, DecisionKind::Move);
  EXPECT_NEAR(d.next_base_W.x_m, 0.35, 1e-12);  // 5 cells ahead is 0.5 m: cut to 0.3 m
  EXPECT_NEAR(d.next_base_W.y_m, 0.05, 1e-12);
  EXPECT_NEAR(d.next_base_W.yaw_rad, std::atan2(0.95, 0.65), 1e-12);
  EXPECT_STREQ(toString(DecisionKind::Grasp), "Grasp");
  EXPECT_STREQ(toString(AbortReason::ViewBudget), "ViewBudget");
}

TEST(ActPerMoMaPolicyCore, StepFillsSnapshotAndMoves) {
  const Fixture f;
  ActPerMoMaPolicy policy(f.target, std::make_shared<FrontReach>());
  StepSnapshot snap;
  const Decision d = policy.step(f.observe(Pose2{0.0, 0.0, 0.0}), snap);
  ASSERT_EQ(d.kind, DecisionKind::Move) << toString(d.abort_reason);
  EXPECT_EQ(policy.name(), "ActPerMoMa");
  EXPECT_EQ(snap.goals.size(), 18u);
  EXPECT_GE(snap.paths.size(), 3u);
  ASSERT_GE(snap.chosen_path, 0);
  EXPECT_LE(d.next_base_W.position().norm(), 0.3 + 1e-9);
  double best = -1.0;
  for (const auto& p : snap.paths) best = std::max(best, p.utility);
  EXPECT_DOUBLE_EQ(snap.paths[static_cast<std::size_t>(snap.chosen_path)].utility, best);
  EXPECT_EQ(policy.viewsUsed(), 1);
}

TEST(ActPerMoMaPolicyCore, AbortsWhenTheViewBudgetIsSpent) {
  const Fixture f;
  ActPerMoMaConfig cfg;
  cfg.max_views = 2;
  ActPerMoMaPolicy policy(f.target, std::make_shared<FrontReach>(), nullptr, cfg);
  StepSnapshot snap;
  Pose2 base{0.0, 0.0, 0.0};
  Decision d = policy.step(f.observe(base), snap);
  ASSERT_EQ(d.kind, DecisionKind::Move);
  d = policy.step(f.observe(d.next_base_W), snap);
  if (d.kind != DecisionKind::Grasp) {
    EXPECT_EQ(d.kind, DecisionKind::Abort);
    EXPECT_EQ(d.abort_reason, AbortReason::ViewBudget);
  }
  EXPECT_EQ(snap.decision.kind, d.kind);
}

TEST(ActPerMoMaPolicyCore, RejectsBadConfig) {
  const Fixture f;
  ActPerMoMaConfig cfg;
  cfg.max_views = 0;
  EXPECT_THROW(ActPerMoMaPolicy(f.target, nullptr, nullptr, cfg), std::invalid_argument);
  EXPECT_THROW(ActPerMoMaPolicy(Aabb{}, nullptr), std::invalid_argument);
}

TEST(BaselinesCore, NaiveHeadsStraightForTheTarget) {
  const Fixture f;
  NaivePolicy naive(f.target);
  StepSnapshot snap;
  const Decision d = naive.step(f.observe(Pose2{0.0, 0.0, 0.0}), snap);
  ASSERT_EQ(d.kind, DecisionKind::Move);
  // A full 0.3 m step, nearly all of it toward the target.
  const Eigen::Vector2d c = f.target.center().head<2>();
  EXPECT_NEAR(d.next_base_W.position().norm(), 0.3, 1e-9);
  EXPECT_GT(c.norm() - (c - d.next_base_W.position()).norm(), 0.2);
  // The chosen goal is the reachable one turning least from the robot's azimuth (pi here).
  ASSERT_GE(snap.chosen_path, 0);
  const auto turn = [&](const SnapshotPath& p) {
    const double a = snap.goals[static_cast<std::size_t>(p.goal_index)].goal.azimuth_rad;
    return std::abs(wrapAngle(a - std::numbers::pi));
  };
  for (const auto& p : snap.paths)
    EXPECT_GE(turn(p) + 1e-12, turn(snap.paths[static_cast<std::size_t>(snap.chosen_path)]));
}

TEST(BaselinesCore, RandomIsSeeded) {
  const Fixture f;
  RandomPolicyConfig cfg;
  cfg.seed = 3;
  RandomPolicy a(f.target, nullptr, cfg), b(f.target, nullptr, cfg);
  StepSnapshot sa, sb;
  Pose2 pa, pb;
  for (int s = 0; s < 3; ++s) {
    const Decision da = a.step(f.observe(pa), sa);
    const Decision db = b.step(f.observe(pb), sb);
    ASSERT_EQ(da.kind, DecisionKind::Move);
    EXPECT_EQ(da.next_base_W, db.next_base_W);
    EXPECT_EQ(sa.chosen_path, sb.chosen_path);
    pa = da.next_base_W;
    pb = db.next_base_W;
  }
}

}  // namespace
}  // namespace apm::core
