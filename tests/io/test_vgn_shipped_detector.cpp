// The shipped weights (models/vgn/actpermoma_vgn.vgnw) load and, on a rendered box, give grasps in
// VGN's frame convention: the finger base outside the box, the approach (z) pointing into it and
// not from below; the best one's contacts' centre on the box and its fingers closing (y) across a
// side they span.
#include <filesystem>
#include <string>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "../core/analytic_depth.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/io/vgn_weights.hpp"

namespace apm::core {
namespace {

constexpr double kCentreTolerance_m = 0.0075;  // one voxel: VGN's position is a voxel index

std::string shippedWeights() {
  return (std::filesystem::path(APM_SOURCE_DIR) / "models" / "vgn" / "actpermoma_vgn.vgnw").string();
}

// A 5 x 7 x 10 cm box (a juice box) on a table, seen as the robot's head camera sees it: from
// four sides, 0.8 m out and 0.6 m above; the TSDF placed as the policy places it.
TsdfVolume renderedBox(const Aabb& box) {
  test::AnalyticScene scene;
  scene.boxes = {box};
  scene.floor = true;
  TsdfVolume tsdf({}, TsdfVolume::originForTarget(box.center(), 0.0));
  const auto intrinsics = test::intrinsics640();
  for (int view = 0; view < 4; ++view) {
    const double a = 0.4 + view * std::numbers::pi / 2.0;
    const Eigen::Vector3d eye = box.center() + Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 0.6);
    const Eigen::Isometry3d T_W_C = test::lookAt(eye, box.center());
    tsdf.integrate(scene.render(intrinsics, T_W_C), intrinsics, T_W_C);
  }
  return tsdf;
}

TEST(VgnShippedWeights, LoadAndGiveGraspsOnABoxInVgnsFrameConvention) {
  const auto network = std::make_shared<const VgnNetwork>(io::readVgnWeights(shippedWeights()));
  const Aabb box{{0.125, 0.115, 0.0}, {0.175, 0.185, 0.10}};
  const TsdfVolume tsdf = renderedBox(box);
  const VgnGraspDetector detector(network);  // q_th 0.8, top grasps kept
  const std::vector<Grasp> grasps = detector.detect(tsdf, box.inflated({0.02, 0.02, 0.0}));
  ASSERT_FALSE(grasps.empty());
  const GripperModel& gripper = detector.config().gripper;
  const double base_to_contacts_m = gripper.finger_depth_m - gripper.fingertip_past_centre_m;
  for (const Grasp& g : grasps) {
    const Eigen::Matrix3d R = g.T_W_G.linear();
    const Eigen::Vector3d centre = g.T_W_G.translation();
    const Eigen::Vector3d base = centre - base_to_contacts_m * R.col(2);  // VGN's frame origin
    EXPECT_GE(g.quality, 0.8);
    EXPECT_FALSE(box.contains(base)) << "finger base inside the box: " << base.transpose();
    EXPECT_GT(R.col(2).dot(box.center() - base), 0.0) << "approach points away from the box";
    EXPECT_LE(R.col(2).z(), 0.0) << "approach from below";
    EXPECT_GT(g.width_m, 0.0);
    EXPECT_LE(g.width_m, gripper.maxWidth_m());
  }
  // The best grasp (the one a policy tries first) also sits on the box and closes across a side
  // the fingers span; a learnt detector's lower-ranked grasps may be worse.
  const Grasp& g = grasps.front();
  const Eigen::Matrix3d R = g.T_W_G.linear();
  const Eigen::Vector3d centre = g.T_W_G.translation();
  EXPECT_TRUE(box.inflated(Eigen::Vector3d::Constant(kCentreTolerance_m)).contains(centre))
      << "contacts' centre off the box: " << centre.transpose();
  // The box's extent along the closing axis (not its 10 cm height) fits between the fingers.
  const Eigen::Vector3d half = 0.5 * (box.max_m - box.min_m);
  const double span = 2.0 * (R.col(1).cwiseAbs().array() * half.array()).sum();
  EXPECT_LE(span, gripper.maxWidth_m() + kCentreTolerance_m) << "closing axis " << R.col(1).transpose();
}

}  // namespace
}  // namespace apm::core
