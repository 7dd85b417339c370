// The antipodal detector on synthetic TSDFs of boxes standing on a table: unobserved space is an
// obstacle for the gripper body, and only grasps whose contacts lie on the target are offered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/target_segmentation.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {
namespace {

// The TSDF cube's origin sits 1 cm above the table (as the reference places it).
constexpr double kTable_m = -0.01;

struct Box {
  Eigen::Vector3d centre, half;
};
Box standing(double x, double y, const Eigen::Vector3d& half) {
  return {{x, y, kTable_m + half.z()}, half};
}
double boxSdf(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (p - b.centre).cwiseAbs() - b.half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// A TSDF of the boxes seen from everywhere: observed wherever the signed distance is above
// -truncation (the band behind each surface), except where `hidden` says so.
TsdfVolume syntheticTsdf(const std::vector<Box>& boxes,
                         const std::function<bool(const Eigen::Vector3d&)>& hidden = {}) {
  TsdfVolume tsdf(TsdfVolume::Config{}, Eigen::Vector3d::Zero());
  const int r = tsdf.resolution();
  std::vector<float> value(tsdf.voxelCount(), 0.0f), weight(tsdf.voxelCount(), 0.0f);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      for (int k = 0; k < r; ++k) {
        const Eigen::Vector3d p = tsdf.voxelCentre_W(i, j, k);
        double sdf = p.z() - kTable_m;
        for (const Box& b : boxes) sdf = std::min(sdf, boxSdf(b, p));
        const std::size_t n = tsdf.index(i, j, k);
        value[n] = static_cast<float>(std::clamp(sdf / tsdf.truncation_m(), -1.0, 1.0));
        const bool seen = sdf > -tsdf.truncation_m() && !(hidden && hidden(p));
        weight[n] = seen ? 1.0f : 0.0f;
      }
  tsdf.setData(std::move(value), std::move(weight));
  return tsdf;
}

// The reference's rough box: the true box widened by 4 cm in x and y, raised by 10 cm on top.
Aabb roughBox(const Box& b) {
  return {b.centre - b.half - Eigen::Vector3d(0.04, 0.04, 0.0),
          b.centre + b.half + Eigen::Vector3d(0.04, 0.04, 0.10)};
}

TEST(TargetGrasps, PalmInUnobservedSpaceIsNotOffered) {
  const Box target = standing(0.15, 0.15, {0.025, 0.025, 0.05});
  // Everything beyond 5.2 cm on the +x side of the box's axis is unseen (the back of the scene).
  const auto hidden = [&](const Eigen::Vector3d& p) { return p.x() > target.centre.x() + 0.052; };
  const TsdfVolume tsdf = syntheticTsdf({target}, hidden);
  const AntipodalGraspDetector detector;
  const std::vector<Grasp> grasps = detector.detect(tsdf, roughBox(target));
  int from_seen_side = 0;
  for (const Grasp& g : grasps) {
    const Eigen::Vector3d approach = g.T_W_G.linear().col(2);
    // From +x the palm (behind the fingers) would sit in the unseen space.
    EXPECT_GT(approach.x(), -0.5) << "grasp approaching from the unseen side at "
                                  << g.T_W_G.translation().transpose();
    from_seen_side += approach.x() > 0.5 ? 1 : 0;
    // No part of the gripper in an unobserved voxel of the grid.
    for (const OrientedBox& b : gripperBoxes(g.T_W_G, detector.config().gripper))
      for (int i = 0; i < tsdf.resolution(); ++i)
        for (int j = 0; j < tsdf.resolution(); ++j)
          for (int k = 0; k < tsdf.resolution(); ++k)
            if (!tsdf.observed(i, j, k) && hidden(tsdf.voxelCentre_W(i, j, k))) {
              EXPECT_FALSE(b.contains(tsdf.voxelCentre_W(i, j, k)));
            }
  }
  EXPECT_GT(from_seen_side, 0) << "the seen side should still offer a grasp";
}

// A thin neighbour 1.5 cm beside the target, its axis inside the target's rough box.
struct NeighbourScene {
  Box target = standing(0.15, 0.15, {0.025, 0.025, 0.05});
  Box neighbour = standing(0.205, 0.15, {0.015, 0.025, 0.05});
};

int graspsNear(const std::vector<Grasp>& grasps, double x, double tolerance_m) {
  return static_cast<int>(std::count_if(grasps.begin(), grasps.end(), [&](const Grasp& g) {
    return std::abs(g.T_W_G.translation().x() - x) < tolerance_m;
  }));
}

TEST(TargetGrasps, GraspOnANeighbourIsRejectedOneOnTheTargetKept) {
  const NeighbourScene s;
  const TsdfVolume tsdf = syntheticTsdf({s.target, s.neighbour});
  const Aabb rough = roughBox(s.target);
  ASSERT_TRUE(rough.contains(s.neighbour.centre));
  AntipodalGraspDetectorConfig any_surface;
  any_surface.target_contacts_only = false;
  const std::vector<Grasp> before = AntipodalGraspDetector(any_surface).detect(tsdf, rough);
  EXPECT_GT(graspsNear(before, s.neighbour.centre.x(), 0.008), 0)
      << "without the rule the neighbour is grasped (the scene tests nothing otherwise)";
  const std::vector<Grasp> after = AntipodalGraspDetector{}.detect(tsdf, rough);
  EXPECT_EQ(graspsNear(after, s.neighbour.centre.x(), 0.01), 0);
  EXPECT_GT(graspsNear(after, s.target.centre.x(), 0.01), 0);
}

TEST(TargetGrasps, SegmentationKeepsTheTargetNotTheNeighbour) {
  const NeighbourScene s;
  const TsdfVolume tsdf = syntheticTsdf({s.target, s.neighbour});
  const std::vector<std::uint8_t> mask = segmentTarget(tsdf, roughBox(s.target));
  int on_target = 0, on_neighbour = 0;
  for (int i = 0; i < tsdf.resolution(); ++i)
    for (int j = 0; j < tsdf.resolution(); ++j)
      for (int k = 0; k < tsdf.resolution(); ++k) {
        if (!mask[tsdf.index(i, j, k)]) continue;
        const Eigen::Vector3d p = tsdf.voxelCentre_W(i, j, k);
        on_target += boxSdf(s.target, p) < 0.0 ? 1 : 0;
        on_neighbour += boxSdf(s.neighbour, p) < 0.0 ? 1 : 0;
      }
  EXPECT_GT(on_target, 100);
  EXPECT_EQ(on_neighbour, 0);
}

}  // namespace
}  // namespace apm::core
