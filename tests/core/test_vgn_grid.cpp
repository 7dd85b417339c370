#include <gtest/gtest.h>

#include <vector>

#include "apm/core/vgn_grid.hpp"

namespace {

using apm::core::TsdfVolume;

TEST(VgnGrid, FollowsOpen3dVoxelPointCloudConvention) {
  TsdfVolume volume(TsdfVolume::Config{0.04, 2, 0.01, 1});
  // index (i * 2 + j) * 2 + k; weights 0 mark unobserved voxels.
  const std::vector<float> tsdf{0.5f, -0.5f, 0.98f, -0.98f, 0.979f, -1.0f, 1.0f, 0.3f};
  const std::vector<float> weight{1, 2, 1, 1, 1, 1, 1, 0};
  volume.setData(tsdf, weight);
  const std::vector<float> grid = apm::core::vgnGrid(volume);
  ASSERT_EQ(grid.size(), 8u);
  EXPECT_FLOAT_EQ(grid[0], 0.75f);
  EXPECT_FLOAT_EQ(grid[1], 0.25f);
  EXPECT_EQ(grid[2], 0.0f);            // tsdf >= 0.98: dropped (far free space)
  const auto open3d = [](float f) { return static_cast<float>((double(f) + 1.0) * 0.5); };
  EXPECT_EQ(grid[3], open3d(-0.98f));  // -0.98 is kept (Open3D: tsdf >= -0.98)
  EXPECT_FLOAT_EQ(grid[4], 0.9895f);
  EXPECT_EQ(grid[5], 0.0f);            // deep inside: dropped
  EXPECT_EQ(grid[6], 0.0f);
  EXPECT_EQ(grid[7], 0.0f);            // unobserved
  EXPECT_EQ(grid[volume.index(0, 1, 1)], open3d(-0.98f));  // same C order [x][y][z] as the volume
}

}  // namespace
