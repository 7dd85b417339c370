#pragma once
// The low-level controller of the paper's "IK-based velocities": resolved-rate control of the
// head camera pose through the holonomic base (vx, vy, wz), the torso and the head pan/tilt.
// One step maps the camera pose error to bounded joint-space rates by damped least squares on the
// camera Jacobian; integrating the rates over dt moves the camera toward the target pose.
#include <string>

#include <Eigen/Geometry>

#include "apm/core/pose2.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct CameraVelocityControllerConfig {
  double max_base_linear_mps = 0.5;    // per axis, holonomic sim base
  double max_base_angular_radps = 1.0;
  double max_torso_mps = 0.07;         // URDF torso velocity limit
  double max_head_radps = 1.0;         // per head joint
  double position_gain_per_s = 1.5;    // desired camera velocity = gain * error
  double orientation_gain_per_s = 1.5;
  double orientation_weight_m = 0.5;   // trade of rad against m in the least squares
  double damping = 1e-4;
  // Base yaw and head pan both turn the camera about a vertical axis; this null-space pull of the
  // pan toward zero resolves that redundancy so the base ends up facing where the camera looks
  // (the reference keeps the base facing the target). 0 disables it.
  double pan_centering_gain_per_s = 1.0;
  [[nodiscard]] std::string validate() const;
};

struct HeadBaseState {
  core::Pose2 base;
  double torso_m = 0.0;
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

// Base rates are in the base frame (what cmd_vel takes).
struct HeadBaseVelocity {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double wz_radps = 0.0;
  double torso_mps = 0.0;
  double pan_radps = 0.0;
  double tilt_radps = 0.0;
};

class CameraVelocityController {
 public:
  CameraVelocityController(const TiagoModel& model, CameraVelocityControllerConfig config = {});

  // Rates (within the bounds, direction kept by uniform scaling) toward T_W_C_target.
  [[nodiscard]] HeadBaseVelocity command(const HeadBaseState& state,
                                         const Eigen::Isometry3d& T_W_C_target) const;
  // state advanced by the command over dt, torso/head clamped to their joint limits.
  [[nodiscard]] HeadBaseState integrate(const HeadBaseState& state, const HeadBaseVelocity& v,
                                        double dt_s) const;
  // command + integrate.
  [[nodiscard]] HeadBaseState step(const HeadBaseState& state,
                                   const Eigen::Isometry3d& T_W_C_target, double dt_s) const {
    return integrate(state, command(state, T_W_C_target), dt_s);
  }

 private:
  const TiagoModel* model_;
  CameraVelocityControllerConfig config_;
};

}  // namespace apm::robot
