#pragma once
// VGN's parallel-jaw gripper as three boxes in the grasp frame G (grasp.hpp): the body the
// antipodal detector keeps clear of the TSDF, and what tests use to check for penetration.
//
// G: origin at the midpoint of the two contacts, z = approach, y = closing axis, x = y cross z.
// The fingers stand open at max_opening_m (pre-grasp: open fully, approach, close, as VGN and the
// reference execute). Along z each finger spans [t - d, t] (d = finger_depth_m,
// t = fingertip_past_centre_m): the fingertips reach t past the contacts and the palm's front
// face lies d - t behind them, so an object whose near face is less than d - t in front of the
// contacts fits. t = 0.02 m (a little under d/2) lets the palm clear a 5 cm deep object grasped
// across its middle, as a 7 cm wide box approached across its 5 cm side. Widths up to
// maxWidth_m() leave each finger a clearance.
#include <array>
#include <string>

#include <Eigen/Geometry>

namespace apm::core {

struct GripperModel {
  double max_opening_m = 0.08;            // VGN (the PAL gripper opens to about 0.09)
  double finger_depth_m = 0.05;           // VGN
  double fingertip_past_centre_m = 0.02;  // t: how far the tips reach past the contacts
  double finger_thickness_m = 0.01;       // along y (PAL finger collision box: 0.01)
  double finger_width_m = 0.02;           // along x
  double palm_depth_m = 0.03;             // along z, behind the fingers
  double palm_width_m = 0.04;             // along x; along y it spans both fingers
  double min_finger_clearance_m = 0.002;  // gap between an open finger and the object it grasps

  // Widest object the open fingers pass around.
  [[nodiscard]] double maxWidth_m() const { return max_opening_m - 2.0 * min_finger_clearance_m; }
  [[nodiscard]] std::string validate() const;  // empty when usable, else the offending field
  bool operator==(const GripperModel&) const = default;
};

// A box with its own pose: centre and axes given by T_W_B, half extents along its axes.
struct OrientedBox {
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();

  [[nodiscard]] bool contains(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_B = T_W_B.linear().transpose() * (p_W - T_W_B.translation());
    return (p_B.cwiseAbs().array() <= half_extents_m.array()).all();
  }
};

// Finger at -y, finger at +y, palm; in the frame of T_W_G.
[[nodiscard]] std::array<OrientedBox, 3> gripperBoxes(const Eigen::Isometry3d& T_W_G,
                                                      const GripperModel& gripper);

}  // namespace apm::core
