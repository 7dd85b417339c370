// The shipped weights (models/vgn/actpermoma_vgn.vgnw) load and, on rendered boxes, give grasps
// in VGN's frame convention: the finger base outside the box, the approach (z) pointing into it
// and not from below; the best one's contacts' centre on the box, its fingers closing along y.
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

// A box on a table, seen as the robot's head camera sees it: from four sides, 0.8 m out and
// 0.6 m above; the TSDF placed as the policy places it.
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

// The box's extent along `axis` (a unit vector): what the fingers must span closing along it.
double extentAlong(const Aabb& box, const Eigen::Vector3d& axis) {
  return ((box.max_m - box.min_m).array() * axis.cwiseAbs().array()).sum();
}

// Boxes from 4 to 11 cm a side, most with one horizontal side the 8 cm gripper cannot span, so
// that closing along the wrong axis shows.
std::vector<Aabb> probeBoxes() {
  const std::vector<Eigen::Vector3d> sizes_m = {{0.05, 0.07, 0.10}, {0.07, 0.05, 0.10}, {0.05, 0.11, 0.06},
                                                {0.11, 0.05, 0.06}, {0.06, 0.06, 0.12}, {0.04, 0.09, 0.08},
                                                {0.09, 0.04, 0.08}, {0.06, 0.10, 0.10}};
  std::vector<Aabb> boxes;
  for (const Eigen::Vector3d& size : sizes_m) {
    const Eigen::Vector3d base(0.15 - size.x() / 2, 0.15 - size.y() / 2, 0.0);
    boxes.push_back({base, base + size});
  }
  return boxes;
}

TEST(VgnShippedWeights, LoadAndGiveGraspsOnBoxesInVgnsFrameConvention) {
  const auto network = std::make_shared<const VgnNetwork>(io::readVgnWeights(shippedWeights()));
  const VgnGraspDetector detector(network);  // q_th 0.8, top grasps kept
  const GripperModel& gripper = detector.config().gripper;
  const double base_to_contacts_m = gripper.finger_depth_m - gripper.fingertip_past_centre_m;
  const double fits_m = gripper.maxWidth_m() + kCentreTolerance_m;
  int spanned_along_y = 0;
  int spanned_along_x = 0;
  for (const Aabb& box : probeBoxes()) {
    SCOPED_TRACE("box " + std::to_string(box.max_m.x() - box.min_m.x()) + " x " +
                 std::to_string(box.max_m.y() - box.min_m.y()) + " x " + std::to_string(box.max_m.z()));
    const std::vector<Grasp> grasps = detector.detect(renderedBox(box), box.inflated({0.02, 0.02, 0.0}));
    ASSERT_FALSE(grasps.empty());
    for (const Grasp& g : grasps) {
      const Eigen::Matrix3d R = g.T_W_G.linear();
      const Eigen::Vector3d base = g.T_W_G.translation() - base_to_contacts_m * R.col(2);  // VGN's origin
      EXPECT_GE(g.quality, 0.8);
      EXPECT_FALSE(box.contains(base)) << "finger base inside the box: " << base.transpose();
      EXPECT_GT(R.col(2).dot(box.center() - base), 0.0) << "approach points away from the box";
      EXPECT_LE(R.col(2).z(), 0.0) << "approach from below";
      EXPECT_GT(g.width_m, 0.0);
      EXPECT_LE(g.width_m, gripper.maxWidth_m());
    }
    const Grasp& best = grasps.front();  // the one a policy tries first
    EXPECT_TRUE(box.inflated(Eigen::Vector3d::Constant(kCentreTolerance_m)).contains(best.T_W_G.translation()))
        << "contacts' centre off the box: " << best.T_W_G.translation().transpose();
    spanned_along_y += extentAlong(box, best.T_W_G.linear().col(1)) <= fits_m ? 1 : 0;
    spanned_along_x += extentAlong(box, best.T_W_G.linear().col(0)) <= fits_m ? 1 : 0;
  }
  // A learnt rotation is imprecise on one box (the shipped weights' best grasp is up to ~25 deg
  // off a face), so the closing axis is checked over all boxes: the box fits between the fingers
  // more often along y, VGN's closing axis, than along x, as it would if the axes were swapped.
  EXPECT_GT(spanned_along_y, spanned_along_x) << "y spans " << spanned_along_y << " boxes, x " << spanned_along_x;
}

}  // namespace
}  // namespace apm::core
