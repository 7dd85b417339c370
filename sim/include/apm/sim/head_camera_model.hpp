#pragma once
// A first kinematic model of the TIAGo++ head camera: base SE(2) + torso lift + head pan/tilt
// -> camera optical frame, from the public URDF numbers (../shared/reference/tiago-dual.md).
// The full robot model (robot/) replaces it once it parses its URDF; until then the simulator
// places its camera with this chain.
#include <optional>

#include <Eigen/Geometry>

#include "apm/core/camera.hpp"
#include "apm/core/pose2.hpp"

namespace apm::sim {

struct HeadJointLimits {
  double torso_min_m = 0.0;
  double torso_max_m = 0.35;
  double pan_min_rad = -1.309;
  double pan_max_rad = 1.309;
  double tilt_min_rad = -1.0472;  // negative looks down
  double tilt_max_rad = 0.7854;
};

struct HeadState {
  core::Pose2 base;        // T_W_B on the floor
  double torso_m = 0.15;   // torso_lift_joint
  double pan_rad = 0.0;    // head_1_joint
  double tilt_rad = 0.0;   // head_2_joint
};

class HeadCameraModel {
 public:
  explicit HeadCameraModel(HeadJointLimits limits = {}) : limits_(limits) {}

  // T_B_C: optical frame (z forward, x right, y down) -> base_footprint.
  [[nodiscard]] Eigen::Isometry3d baseToCamera(double torso_m, double pan_rad,
                                               double tilt_rad) const;
  // T_W_C for a full head state.
  [[nodiscard]] Eigen::Isometry3d cameraPose(const HeadState& state) const;

  // Pan and tilt that put p_W on the optical axis (within limits); nullopt if the point is
  // out of the head's range or behind it. Keeps base and torso of `state`.
  [[nodiscard]] std::optional<HeadState> lookAt(const HeadState& state,
                                                const Eigen::Vector3d& p_W) const;

  [[nodiscard]] const HeadJointLimits& limits() const { return limits_; }

 private:
  HeadJointLimits limits_;
};

}  // namespace apm::sim
