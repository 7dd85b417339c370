// eq. (2) and (3) numerics, with and without the path-length weighting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "apm/core/path_utility.hpp"

namespace apm::core {
namespace {

TEST(PathUtility, InformationUtilityWeightsByInverseSquaredDistance) {
  PathUtilityConfig cfg;
  cfg.best_height_per_position = false;
  const std::vector<ViewGain> views{{100.0, 0.5, 0}, {40.0, 1.0, 1}, {9.0, 0.1, 2}};
  // 100 / 0.25 + 40 / 1 + 9 / 0.3^2 (clamped) = 400 + 40 + 100.
  EXPECT_DOUBLE_EQ(pathInformationUtility(views, cfg), 540.0);
  cfg.distance_weighting = false;
  EXPECT_DOUBLE_EQ(pathInformationUtility(views, cfg), 149.0);
}

TEST(PathUtility, InformationUtilityKeepsBestHeightPerPosition) {
  const PathUtilityConfig cfg;  // best_height_per_position
  const std::vector<ViewGain> views{{100.0, 0.5, 0}, {120.0, 0.5, 0}, {40.0, 2.0, 1}, {0.0, 2.0, 1}};
  EXPECT_DOUBLE_EQ(pathInformationUtility(views, cfg), 480.0 + 10.0);
  EXPECT_DOUBLE_EQ(pathInformationUtility({}, cfg), 0.0);
}

// R = 1 for a grasp whose x in the base frame lies in [0.4, 0.6] and |y| < 0.1, else 0.
class BoxReach final : public ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d& T_W_G, const Pose2& base) const override {
    const Eigen::Vector3d p_B = base.toIsometry().inverse() * T_W_G.translation();
    ++calls;
    return (p_B.x() >= 0.4 && p_B.x() <= 0.6 && std::abs(p_B.y()) < 0.1) ? scale : 0.0;
  }
  double scale = 1.0;
  mutable int calls = 0;
};

Grasp graspAt(double x, double y) {
  Grasp g;
  g.T_W_G.translation() = Eigen::Vector3d(x, y, 0.8);
  return g;
}

TEST(PathUtility, ReachYawsSpreadAroundFacingTheTarget) {
  const auto yaws = reachYaws({1.0, 0.0}, {0.0, 0.0});
  ASSERT_EQ(yaws.size(), 5u);
  const double pi = std::numbers::pi;
  const double expected[5] = {pi / 2, 3 * pi / 4, pi, -3 * pi / 4, -pi / 2};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(std::abs(wrapAngle(yaws[i] - expected[i])), 0.0, 1e-12);
  PathUtilityConfig one;
  one.reach_yaw_count = 1;
  EXPECT_NEAR(std::abs(reachYaws({1.0, 0.0}, {0.0, 0.0}, one)[0]), pi, 1e-12);
}

TEST(PathUtility, ExecutionUtilityIsBestReachOverPathLength) {
  BoxReach reach;
  // Base at (1, 0) facing the target at the origin: base x axis = -x_W.
  // Grasp A at (0.5, 0): 0.5 ahead, reachable facing. Grasp B at (1, 0.5): 0.5 to the base's
  // right... reachable only at yaw facing + (-pi/2)? base yaw -pi/2 looks along -y_W; B is at +y.
  // Facing +y (yaw pi/2 = facing - pi/2) puts B 0.5 ahead.
  const std::vector<Grasp> grasps{graspAt(1.0, 0.5), graspAt(0.5, 0.0)};
  const ExecUtility e = pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 2.0);
  EXPECT_EQ(e.best_grasp, 0);  // both reach 1; the earlier one wins ties
  EXPECT_DOUBLE_EQ(e.best_reach, 1.0);
  EXPECT_NEAR(e.base_yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(e.j_exec, 0.5);  // 1 / 2 m
  EXPECT_EQ(reach.calls, 10);       // 5 yaws x 2 grasps

  // The length is not clamped at eq. (2)'s 0.3 m (the reference divides by the raw length), only
  // at 1 cm; the no-weights ablation takes R itself.
  reach.scale = 0.6;
  EXPECT_DOUBLE_EQ(pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 0.1).j_exec, 6.0);
  EXPECT_DOUBLE_EQ(pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 0.0).j_exec, 60.0);
  PathUtilityConfig plain;
  plain.distance_weighting = false;
  EXPECT_DOUBLE_EQ(pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 4.0, plain).j_exec,
                   0.6);
}

TEST(PathUtility, ExecutionUtilityZeroWithoutReachableGrasp) {
  BoxReach reach;
  const std::vector<Grasp> grasps{graspAt(3.0, 3.0)};
  const ExecUtility e = pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 1.0);
  EXPECT_EQ(e.best_grasp, -1);
  EXPECT_DOUBLE_EQ(e.j_exec, 0.0);
  EXPECT_NEAR(std::abs(e.base_yaw_rad), std::numbers::pi, 1e-12);  // facing
  EXPECT_DOUBLE_EQ(pathExecutionUtility(reach, {}, {1.0, 0.0}, {0.0, 0.0}, 1.0).j_exec, 0.0);
}

// R = the grasp's height, whatever the base: grasps rank by it.
class HeightReach final : public ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d& T_W_G, const Pose2&) const override {
    return std::max(0.0, T_W_G.translation().z());
  }
};

TEST(PathUtility, QualityFirstChoiceTakesTheFirstReachableGraspAndKeepsEq3) {
  HeightReach reach;
  // Ordered by quality as the tracker orders them: the best one unreachable, then R 0.3, 0.9.
  std::vector<Grasp> grasps(3);
  grasps[0].T_W_G.translation().z() = -1.0;
  grasps[1].T_W_G.translation().z() = 0.3;
  grasps[2].T_W_G.translation().z() = 0.9;
  const ExecUtility by_reach = pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 2.0);
  EXPECT_EQ(by_reach.best_grasp, 2);
  PathUtilityConfig quality_first;
  quality_first.grasp_choice = GraspChoice::BestQualityReachable;
  const ExecUtility by_quality =
      pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 2.0, quality_first);
  EXPECT_EQ(by_quality.best_grasp, 1);
  EXPECT_DOUBLE_EQ(by_quality.best_reach, 0.3);
  EXPECT_DOUBLE_EQ(by_quality.j_exec, by_reach.j_exec);  // eq. (3): the best R over length
  EXPECT_DOUBLE_EQ(by_quality.j_exec, 0.45);
  grasps.resize(1);  // nothing reachable: no grasp either way
  EXPECT_EQ(pathExecutionUtility(reach, grasps, {1.0, 0.0}, {0.0, 0.0}, 2.0, quality_first).best_grasp,
            -1);
}

}  // namespace
}  // namespace apm::core
