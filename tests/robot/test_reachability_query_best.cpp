// ReachabilityMap::queryBest shares the pose transform and its orientation bin between the arms;
// it must give exactly max(query(Left), query(Right)), the plain per-arm lookups, for any pose.
#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <vector>

#include "apm/core/random.hpp"
#include "apm/robot/reachability_map.hpp"

namespace apm::robot {
namespace {

// Coarse grids (0.1 m, pi/4 bins) so that a map with a cell in most slots stays small.
ReachabilityGridSpec coarseGrid(Arm arm, std::array<int, 3> angle_bins = {8, 4, 8}) {
  ReachabilityGridSpec g;
  g.position_resolution_m = 0.1;
  g.position_bins = {24, 20, 25};
  g.angle_bins = angle_bins;
  if (arm == Arm::Right) g.min_m.y() = -(g.min_m.y() + 20 * 0.1);
  return g;
}

// A cell in about 3 of 4 slots, with a pseudo-random level: any mix-up of voxels, orientations
// or arms shows as a different score.
ArmReachabilityMap syntheticArm(const ReachabilityGridSpec& spec, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<std::int32_t> voxel_block(spec.voxelCount(), -1);
  std::vector<ArmReachabilityMap::Block> blocks;
  std::vector<ReachabilityCell> cells;
  for (std::uint32_t v = 0; v < spec.voxelCount(); ++v) {
    if (rng.uniform01() < 0.1) continue;  // some voxels empty
    ArmReachabilityMap::Block block;
    block.first_cell = static_cast<std::uint32_t>(cells.size());
    std::uint16_t count = 0;
    for (std::uint32_t o = 0; o < spec.orientationCount(); ++o) {
      if (o % 64 == 0) block.prefix[o / 64] = count;
      if (rng.uniform01() < 0.25) continue;
      block.bits[o / 64] |= std::uint64_t{1} << (o % 64);
      cells.push_back(ReachabilityCell::make(
          static_cast<std::uint16_t>(rng.uniformInt(1, ReachabilityCell::kMaxLevel)), 1));
      ++count;
    }
    for (std::uint32_t w = (spec.orientationCount() + 63) / 64; w < ArmReachabilityMap::kMaxOrientationWords; ++w)
      block.prefix[w] = count;
    voxel_block[v] = static_cast<std::int32_t>(blocks.size());
    blocks.push_back(block);
  }
  return ArmReachabilityMap(spec, 0.1, std::move(voxel_block), std::move(blocks), std::move(cells));
}

Eigen::Isometry3d randomPose(core::Rng& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                             rng.uniform(-1, 1));
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-0.5, 2.3));
  return T;
}

// Axis-aligned rotations put Euler angles on bin edges and in gimbal lock, signed zeros included.
Eigen::Isometry3d axisAlignedPose(core::Rng& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double h = std::numbers::pi / 2;
  T.linear() = (Eigen::AngleAxisd(h * static_cast<double>(rng.uniformInt(0, 3)), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(h * static_cast<double>(rng.uniformInt(0, 3)), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(h * static_cast<double>(rng.uniformInt(0, 3)), Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  // Positions on voxel edges too (multiples of 0.05 m).
  T.translation() = 0.05 * Eigen::Vector3d(static_cast<double>(rng.uniformInt(-30, 30)),
                                           static_cast<double>(rng.uniformInt(-30, 30)),
                                           static_cast<double>(rng.uniformInt(-5, 40)));
  return T;
}

void expectQueryBestIsTheMaxOfBothArms(const ReachabilityMap& map) {
  core::Rng rng(3);
  int reached = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Isometry3d T_W_G = k % 2 == 0 ? randomPose(rng) : axisAlignedPose(rng);
    const core::Pose2 base = k % 4 < 2 ? core::Pose2{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                                                     rng.uniform(-3.2, 3.2)}
                                       : core::Pose2{0.0, 0.0, 0.0};
    const double plain = std::max(map.query(Arm::Left, T_W_G, base), map.query(Arm::Right, T_W_G, base));
    ASSERT_EQ(map.queryBest(T_W_G, base), plain) << "pose " << k;
    reached += plain > 0.0 ? 1 : 0;
  }
  EXPECT_GT(reached, 5000);  // the poses exercise the map, not only its outside
}

TEST(ReachabilityQueryBest, EqualsTheBestOfThePerArmQueries) {
  const ReachabilityMap map(syntheticArm(coarseGrid(Arm::Left), 1), syntheticArm(coarseGrid(Arm::Right), 2),
                            ReachabilityBuildInfo{});
  ASSERT_EQ(map.arm(Arm::Left).validate(), "");
  ASSERT_EQ(map.arm(Arm::Right).validate(), "");
  expectQueryBestIsTheMaxOfBothArms(map);
}

TEST(ReachabilityQueryBest, EqualsTheBestOfThePerArmQueriesOnDifferentAngleBins) {
  const ReachabilityMap map(syntheticArm(coarseGrid(Arm::Left), 1),
                            syntheticArm(coarseGrid(Arm::Right, {4, 4, 8}), 2), ReachabilityBuildInfo{});
  ASSERT_EQ(map.arm(Arm::Right).validate(), "");
  expectQueryBestIsTheMaxOfBothArms(map);
}

}  // namespace
}  // namespace apm::robot
