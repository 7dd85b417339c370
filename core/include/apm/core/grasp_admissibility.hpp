#pragma once
// The grasp detectors' admissibility filters (the reference's, both detectors share them): the
// grasp inside the target box and high enough above the TSDF origin, no approach from below, and
// top grasps dropped when asked.
//
// Which point of the gripper each position filter tests (GraspFilterPoints): the reference filters
// VGN's grasp frame, whose origin is the finger base, d - t behind our contact centre along the
// approach z (d = finger_depth_m, t = fingertip_past_centre_m; gripper_model.hpp). Its height
// filter tests that finger base; its box filter tests the fingertip point, the finger base + d z
// (our centre + t z). For a downward approach the finger base lies above the centre, so the
// reference admits grasps tilted down on a low object (a 36 mm banana) that the contact centre
// rule, up to d - t stricter in height, refuses. The limit holds the finger base only: the
// fingertips reach d further along the approach, so a steep approach on a low object can put
// them (and the open fingers' lower edges) below the table top, which lies outside the TSDF.
#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/gripper_model.hpp"

namespace apm::core {

enum class GraspFilterPoints : std::uint8_t {
  Reference,      // height: the finger base (VGN's origin); box: the fingertip point
  ContactCentre,  // both at the contact centre (the grasp frame's origin)
};

// "reference", "contact_centre".
[[nodiscard]] std::string toString(GraspFilterPoints points);
// Throws std::invalid_argument naming `name` unless it is one of toString's names.
[[nodiscard]] GraspFilterPoints graspFilterPointsFromString(const std::string& name);

// Points of the grasp at T_W_G (grasp.hpp: origin at the contact centre, z = approach).
// The finger base, VGN's grasp frame origin: centre + (t - d) z.
[[nodiscard]] Eigen::Vector3d fingerBase_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper);
// The fingertip point: centre + t z (the finger base + d z).
[[nodiscard]] Eigen::Vector3d fingertip_W(const Eigen::Isometry3d& T_W_G, const GripperModel& gripper);
// The point the height filter tests and the one the box filter tests, under `points`.
[[nodiscard]] Eigen::Vector3d heightFilterPoint_W(const Eigen::Isometry3d& T_W_G,
                                                  const GripperModel& gripper,
                                                  GraspFilterPoints points);
[[nodiscard]] Eigen::Vector3d boxFilterPoint_W(const Eigen::Isometry3d& T_W_G,
                                               const GripperModel& gripper,
                                               GraspFilterPoints points);

// The filters of one detection (the detector configs' fields, the height limit made absolute).
struct GraspFilters {
  GripperModel gripper;
  GraspFilterPoints points = GraspFilterPoints::Reference;
  double min_z_W = 0.0;                 // the height point's z must exceed this
  double max_approach_up_z = 0.0;       // approach z_W.z above this = from below
  bool reject_top_grasps = false;
  double top_grasp_min_down_z = 0.7071; // a top grasp: z_W.z < -this
  // Every corner of the open gripper's boxes (gripper_model.hpp) must lie above this: the table
  // top plus a clearance, which the TSDF does not see (it starts above the table). -infinity:
  // no such check (the reference's).
  double min_gripper_z_W = -std::numeric_limits<double>::infinity();
};

// Table checks of the detector configs: the table top lies TsdfVolume::kOriginAboveBottom_m
// below the TSDF origin; off gives -infinity.
[[nodiscard]] double minGripperZ_W(bool table_check, double tsdf_origin_z_W,
                                   double table_clearance_m);

// Whether a grasp at T_W_G passes every filter: its box point inside target_box_W, its height
// point above min_z_W (by more than 1e-9 m, so that a point exactly at the limit fails whatever
// the rounding), not from below, not a rejected top grasp, the open gripper above min_gripper_z_W.
[[nodiscard]] bool graspAdmissible(const Eigen::Isometry3d& T_W_G, const Aabb& target_box_W,
                                   const GraspFilters& filters);

}  // namespace apm::core
