#include "apm/core/grasp_admissibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "apm/core/tsdf_volume.hpp"

namespace apm::core {
namespace {

// The height point must clear the limit by more than this. VGN's finger bases lie on the voxel
// layers and the limit (origin + 3 cm = 4 voxels of 7.5 mm) on one of them; recomputed from our
// grasp frame such a finger base lands ~1e-17 m above or below it depending on the rotation's
// rounding. The margin decides that tie as exact arithmetic does (not above: rejected).
constexpr double kHeightTieMargin_m = 1e-9;

}  // namespace

std::string toString(GraspFilterPoints points) {
  switch (points) {
    case GraspFilterPoints::Reference: return "reference";
    case GraspFilterPoints::ContactCentre: return "contact_centre";
  }
  return "reference";
}

GraspFilterPoints graspFilterPointsFromString(const std::string& name) {
  for (const GraspFilterPoints p : {GraspFilterPoints::Reference, GraspFilterPoints::ContactCentre})
    if (name == toString(p)) return p;
  throw std::invalid_argument("unknown grasp filter points '" + name +
                              "' (expected 'reference' or 'contact_centre')");
}

Eigen::Vector3d fingerBase_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper) {
  const double along = gripper.fingertip_past_centre_m - gripper.finger_depth_m;
  return T_W_G.translation() + along * T_W_G.linear().col(2);
}

Eigen::Vector3d fingertip_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper) {
  return T_W_G.translation() + gripper.fingertip_past_centre_m * T_W_G.linear().col(2);
}

Eigen::Vector3d heightFilterPoint_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper,
                                    GraspFilterPoints points) {
  return points == GraspFilterPoints::Reference ? fingerBase_W(T_W_G, gripper) : T_W_G.translation();
}

Eigen::Vector3d boxFilterPoint_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper,
                                 GraspFilterPoints points) {
  return points == GraspFilterPoints::Reference ? fingertip_W(T_W_G, gripper) : T_W_G.translation();
}

namespace {

// The lowest corner of the open gripper's three boxes.
double lowestGripperZ_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const OrientedBox& box : gripperBoxes(T_W_G, gripper)) {
    // A box's lowest corner lies |R_zk| * h_k below its centre along each of its axes k.
    const Eigen::Matrix3d& R = box.T_W_B.linear();
    double drop = 0.0;
    for (int k = 0; k < 3; ++k) drop += std::abs(R(2, k)) * box.half_extents_m[k];
    lowest = std::min(lowest, box.T_W_B.translation().z() - drop);
  }
  return lowest;
}

}  // namespace

bool graspAdmissible(const Eigen::Isometry3d& T_W_G, const Aabb& target_box_W,
                     const GraspFilters& f) {
  const double approach_z = T_W_G.linear().col(2).z();
  if (approach_z > f.max_approach_up_z) return false;  // from below
  if (f.reject_top_grasps && approach_z < -f.top_grasp_min_down_z) return false;
  if (!(heightFilterPoint_W(T_W_G, f.gripper, f.points).z() > f.min_z_W + kHeightTieMargin_m))
    return false;
  if (!target_box_W.contains(boxFilterPoint_W(T_W_G, f.gripper, f.points))) return false;
  return !std::isfinite(f.min_gripper_z_W) || lowestGripperZ_W(T_W_G, f.gripper) > f.min_gripper_z_W;
}

double minGripperZ_W(bool table_check, double tsdf_origin_z_W, double table_clearance_m) {
  if (!table_check) return -std::numeric_limits<double>::infinity();
  return tsdf_origin_z_W - TsdfVolume::kOriginAboveBottom_m + table_clearance_m;
}

}  // namespace apm::core
