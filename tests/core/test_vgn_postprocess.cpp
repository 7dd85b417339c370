#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "apm/core/vgn_postprocess.hpp"

namespace {

using apm::core::kVgnVoxelCount;
using apm::core::VgnOutput;
using apm::core::VgnPostprocessConfig;

std::size_t at(int i, int j, int k) { return (std::size_t(i) * 40 + j) * 40 + k; }

// Quality q everywhere, identity rotation, width 4 voxels.
VgnOutput uniformOutput(float q) {
  VgnOutput o{std::vector<float>(kVgnVoxelCount, q), std::vector<float>(4 * kVgnVoxelCount, 0.0f),
              std::vector<float>(kVgnVoxelCount, 4.0f)};
  std::fill(o.rotation.begin() + 3 * kVgnVoxelCount, o.rotation.end(), 1.0f);  // w
  return o;
}

std::vector<float> freeGrid() { return std::vector<float>(kVgnVoxelCount, 0.75f); }

TEST(VgnPostprocess, GaussianIsSciPysNormalisedKernelWithNearestEdges) {
  VgnOutput o = uniformOutput(0.0f);
  o.quality[at(20, 20, 20)] = 1.0f;
  o.quality[at(0, 0, 0)] = 1.0f;
  const std::vector<float> q = apm::core::vgnProcessQuality(freeGrid(), o);
  double sum = 0;
  for (int x = -4; x <= 4; ++x) sum += std::exp(-0.5 * x * x);
  EXPECT_NEAR(q[at(20, 20, 20)], std::pow(1.0 / sum, 3), 1e-7);
  EXPECT_NEAR(q[at(21, 20, 20)], std::pow(1.0 / sum, 3) * std::exp(-0.5), 1e-7);
  double mass = 0;
  for (int i = 15; i <= 25; ++i)
    for (int j = 15; j <= 25; ++j)
      for (int k = 15; k <= 25; ++k) mass += q[at(i, j, k)];
  EXPECT_NEAR(mass, 1.0, 1e-5);
  // At the corner the repeated edge value collects the weights of the offsets -4..0 on each axis.
  double corner = 0;
  for (int x = -4; x <= 0; ++x) corner += std::exp(-0.5 * x * x);
  EXPECT_NEAR(q[at(0, 0, 0)], std::pow(corner / sum, 3), 1e-6);
}

TEST(VgnPostprocess, KeepsTheObservedSurfaceBandOnly) {
  // x <= 19 observed free, x = 20..23 unobserved, x >= 24 observed inside.
  std::vector<float> grid(kVgnVoxelCount, 0.0f);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) grid[at(i, j, k)] = i <= 19 ? 0.75f : i >= 24 ? 0.25f : 0.0f;
  VgnPostprocessConfig c;
  c.quality_sigma_voxels = 0.0;
  const std::vector<float> q = apm::core::vgnProcessQuality(grid, uniformOutput(0.5f), c);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(q[at(i, 7, 9)], i <= 21 ? 0.5f : 0.0f) << i;  // 2 steps
  // The dilation does not enter the inside: free next to inside stops there.
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) grid[at(i, j, k)] = i <= 19 ? 0.75f : 0.25f;
  const std::vector<float> q2 = apm::core::vgnProcessQuality(grid, uniformOutput(0.5f), c);
  EXPECT_EQ(q2[at(19, 3, 3)], 0.5f);
  EXPECT_EQ(q2[at(20, 3, 3)], 0.0f);
}

TEST(VgnPostprocess, RejectsWidthsOutsideTheRange) {
  VgnOutput o = uniformOutput(0.5f);
  o.width[at(5, 5, 5)] = 1.0f;
  o.width[at(6, 5, 5)] = 9.5f;
  VgnPostprocessConfig c;
  c.quality_sigma_voxels = 0.0;
  const std::vector<float> q = apm::core::vgnProcessQuality(freeGrid(), o, c);
  EXPECT_EQ(q[at(5, 5, 5)], 0.0f);
  EXPECT_EQ(q[at(6, 5, 5)], 0.0f);
  EXPECT_EQ(q[at(7, 5, 5)], 0.5f);
}

TEST(VgnPostprocess, ThresholdAndSciPysAsymmetricMaximumWindow) {
  VgnOutput o = uniformOutput(0.0f);
  std::vector<float> q(kVgnVoxelCount, 0.0f);
  q[at(10, 10, 10)] = 0.95f;  // window x in [8, 11]: does not see (12, 10, 10)
  q[at(12, 10, 10)] = 0.97f;
  q[at(20, 20, 20)] = 0.95f;  // window x in [18, 21]: sees the larger (21, 20, 20)
  q[at(21, 20, 20)] = 0.96f;
  q[at(30, 30, 30)] = 0.85f;  // below 0.9
  o.rotation[0 * kVgnVoxelCount + at(12, 10, 10)] = 1.0f;  // x = 1, w = 1: normalised on output
  const auto grasps = apm::core::vgnSelectGrasps(q, o);
  ASSERT_EQ(grasps.size(), 3u);
  EXPECT_EQ(grasps[0].voxel, Eigen::Vector3i(10, 10, 10));
  EXPECT_EQ(grasps[1].voxel, Eigen::Vector3i(12, 10, 10));
  EXPECT_EQ(grasps[2].voxel, Eigen::Vector3i(21, 20, 20));
  EXPECT_FLOAT_EQ(grasps[1].quality, 0.97f);
  EXPECT_NEAR(grasps[1].rotation.x(), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(grasps[1].rotation.w(), std::sqrt(0.5), 1e-6);
  EXPECT_FLOAT_EQ(grasps[1].width_voxels, 4.0f);
}

TEST(VgnPostprocess, PoseIsIndexTimesVoxelSize) {
  apm::core::VgnVoxelGrasp g{{2, 3, 4}, Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ())), 4.0f, 0.95f};
  const Eigen::Isometry3d T = apm::core::vgnGraspPose_G(g, 0.0075);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.015, 0.0225, 0.03)));
  EXPECT_NEAR(T.linear()(0, 0), std::cos(0.5), 1e-6);
}

TEST(VgnPostprocess, RejectsBadSizesAndConfig) {
  EXPECT_THROW((void)apm::core::vgnDetectGrasps(std::vector<float>(10), uniformOutput(0.5f)), std::invalid_argument);
  VgnPostprocessConfig c;
  c.min_width_voxels = 10.0;
  try {
    (void)apm::core::vgnDetectGrasps(freeGrid(), uniformOutput(0.5f), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_width_voxels"), std::string::npos);
  }
}

}  // namespace
