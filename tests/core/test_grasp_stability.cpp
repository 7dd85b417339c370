// GraspStabilityTracker: a grasp is stable once its voxel (or a neighbour) held a good grasp for
// n_stab consecutive steps (paper II-C, II-E).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "apm/core/grasp_stability.hpp"

namespace apm::core {
namespace {

Grasp at(int i, int j, int k, double quality) {
  Grasp g;
  g.voxel = Eigen::Vector3i(i, j, k);
  g.quality = quality;
  g.T_W_G.translation() = Eigen::Vector3d(i, j, k) * 0.0075;
  return g;
}

GraspStabilityTracker tracker(int window, GraspStabilityConfig::Rule rule = GraspStabilityConfig::Rule::kEveryStep) {
  GraspStabilityConfig cfg;
  cfg.window_steps = window;
  cfg.rule = rule;
  return GraspStabilityTracker(cfg);
}

TEST(GraspStability, WindowOneKeepsGraspsAboveThresholdBestFirst) {
  auto t = tracker(1);
  const auto stable = t.update({at(1, 1, 1, 0.85), at(5, 5, 5, 0.95), at(9, 9, 9, 0.7)});
  ASSERT_EQ(stable.size(), 2u);
  EXPECT_EQ(stable[0].voxel, Eigen::Vector3i(5, 5, 5));
  EXPECT_EQ(stable[1].voxel, Eigen::Vector3i(1, 1, 1));
  EXPECT_EQ(t.steps(), 1u);
}

TEST(GraspStability, WindowThreeNeedsThreeConsecutiveSteps) {
  auto t = tracker(3);
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.9)}).empty());
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.9)}).empty());
  const auto third = t.update({at(4, 4, 4, 0.92)});
  ASSERT_EQ(third.size(), 1u);
  EXPECT_DOUBLE_EQ(third[0].quality, 0.92);  // this step's quality
  EXPECT_EQ(t.update({at(4, 4, 4, 0.9)}).size(), 1u);  // stays stable while it persists
}

TEST(GraspStability, QualityDropResetsTheCount) {
  auto t = tracker(3);
  (void)t.update({at(4, 4, 4, 0.9)});
  (void)t.update({at(4, 4, 4, 0.9)});
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.5)}).empty());  // below q_th: not stable, breaks the run
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.9)}).empty());
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.9)}).empty());
  EXPECT_EQ(t.update({at(4, 4, 4, 0.9)}).size(), 1u);
}

TEST(GraspStability, MissingStepResetsTheCount) {
  auto t = tracker(2);
  (void)t.update({at(4, 4, 4, 0.9)});
  EXPECT_TRUE(t.update({}).empty());
  EXPECT_TRUE(t.update({at(4, 4, 4, 0.9)}).empty());
  EXPECT_EQ(t.update({at(4, 4, 4, 0.9)}).size(), 1u);
}

TEST(GraspStability, NeighbourVoxelsMatchFartherOnesDoNot) {
  auto t = tracker(2);
  (void)t.update({at(10, 10, 10, 0.9), at(20, 20, 20, 0.9)});
  // (11, 9, 11) is within one voxel of (10, 10, 10); (22, 20, 20) is two away from (20, 20, 20).
  const auto stable = t.update({at(11, 9, 11, 0.9), at(22, 20, 20, 0.95)});
  ASSERT_EQ(stable.size(), 1u);
  EXPECT_EQ(stable[0].voxel, Eigen::Vector3i(11, 9, 11));

  GraspStabilityConfig exact;
  exact.window_steps = 2;
  exact.match_radius_vox = 0;
  GraspStabilityTracker t0(exact);
  (void)t0.update({at(10, 10, 10, 0.9)});
  EXPECT_TRUE(t0.update({at(11, 10, 10, 0.9)}).empty());
}

TEST(GraspStability, ResetForgetsHistory) {
  auto t = tracker(2);
  (void)t.update({at(3, 3, 3, 0.9)});
  t.reset();
  EXPECT_EQ(t.steps(), 0u);
  EXPECT_TRUE(t.update({at(3, 3, 3, 0.9)}).empty());
  EXPECT_EQ(t.update({at(3, 3, 3, 0.9)}).size(), 1u);
}

TEST(GraspStability, WindowMeanRuleFollowsTheReference) {
  // Reference: present at every step (any quality) and the window mean above q_th.
  auto t = tracker(2, GraspStabilityConfig::Rule::kWindowMean);
  (void)t.update({at(3, 3, 3, 0.7)});
  EXPECT_EQ(t.update({at(3, 3, 3, 0.95)}).size(), 1u);  // mean 0.825 > 0.8
  auto every = tracker(2);
  (void)every.update({at(3, 3, 3, 0.7)});
  EXPECT_TRUE(every.update({at(3, 3, 3, 0.95)}).empty());  // 0.7 < q_th at step one
  auto low = tracker(2, GraspStabilityConfig::Rule::kWindowMean);
  (void)low.update({at(3, 3, 3, 0.6)});
  EXPECT_TRUE(low.update({at(3, 3, 3, 0.95)}).empty());  // mean 0.775
}

TEST(GraspStability, WindowMeanRanksByTheMean) {
  // Reference: stable grasps sorted by their mean quality over the window.
  auto t = tracker(2, GraspStabilityConfig::Rule::kWindowMean);
  (void)t.update({at(1, 1, 1, 0.99), at(9, 9, 9, 0.81)});
  const auto stable = t.update({at(1, 1, 1, 0.82), at(9, 9, 9, 0.9)});  // means 0.905, 0.855
  ASSERT_EQ(stable.size(), 2u);
  EXPECT_EQ(stable[0].voxel, Eigen::Vector3i(1, 1, 1));
  EXPECT_DOUBLE_EQ(stable[0].quality, 0.82);  // this step's quality
  EXPECT_EQ(GraspStabilityConfig{}.rule, GraspStabilityConfig::Rule::kWindowMean);
}

TEST(GraspStability, DeterministicOrder) {
  auto a = tracker(1), b = tracker(1);
  const std::vector<Grasp> in = {at(2, 0, 0, 0.9), at(1, 0, 0, 0.9), at(0, 5, 0, 0.95), at(1, 0, 0, 0.9)};
  const auto sa = a.update(in), sb = b.update(in);
  ASSERT_EQ(sa.size(), 4u);
  EXPECT_EQ(sa[0].voxel, Eigen::Vector3i(0, 5, 0));
  EXPECT_EQ(sa[1].voxel, Eigen::Vector3i(1, 0, 0));
  EXPECT_EQ(sa[2].voxel, Eigen::Vector3i(1, 0, 0));
  EXPECT_EQ(sa[3].voxel, Eigen::Vector3i(2, 0, 0));
  for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].voxel, sb[i].voxel);
}

TEST(GraspStability, RejectsBadConfig) {
  GraspStabilityConfig cfg;
  cfg.window_steps = 0;
  EXPECT_THROW(GraspStabilityTracker{cfg}, std::invalid_argument);
  cfg = {};
  cfg.quality_threshold = -0.1;
  EXPECT_THROW(GraspStabilityTracker{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace apm::core
