#include "apm/sim/head_camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apm::sim {
namespace {

// URDF joint origin: translation then fixed-axis roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d urdfOrigin(double x, double y, double z, double roll, double pitch,
                             double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Eigen::Isometry3d rotZ(double angle_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

constexpr double kHalfPi = std::numbers::pi / 2.0;

}  // namespace

Eigen::Isometry3d HeadCameraModel::baseToCamera(double torso_m, double pan_rad,
                                                double tilt_rad) const {
  // base_footprint -> base_link -> torso_fixed_link -> torso_lift_link (prismatic z).
  const Eigen::Isometry3d T_B_torso = urdfOrigin(-0.062, 0.0, 0.0985 + 0.193 + 0.597 + torso_m,
                                                 0, 0, 0);
  const Eigen::Isometry3d T_torso_head1 = urdfOrigin(0.182, 0, 0, 0, 0, 0) * rotZ(pan_rad);
  const Eigen::Isometry3d T_head1_head2 = urdfOrigin(0.005, 0, 0.098, kHalfPi, 0, 0) * rotZ(tilt_rad);
  const Eigen::Isometry3d T_head2_xtion = urdfOrigin(0.0908, 0.08, 0, -kHalfPi, 0, 0);
  const Eigen::Isometry3d T_xtion_rgb = urdfOrigin(0, 0.022, 0, 0, 0, 0);
  const Eigen::Isometry3d T_rgb_optical = urdfOrigin(0, 0, 0, -kHalfPi, 0, -kHalfPi);
  return T_B_torso * T_torso_head1 * T_head1_head2 * T_head2_xtion * T_xtion_rgb * T_rgb_optical;
}

Eigen::Isometry3d HeadCameraModel::cameraPose(const HeadState& state) const {
  return state.base.toIsometry() * baseToCamera(state.torso_m, state.pan_rad, state.tilt_rad);
}

std::optional<HeadState> HeadCameraModel::lookAt(const HeadState& state,
                                                 const Eigen::Vector3d& p_W) const {
  // Gauss-Newton on the point's bearing in the optical frame: the camera is offset from both
  // joint axes, so a closed form would only be approximate.
  HeadState s = state;
  const Eigen::Isometry3d T_W_B = state.base.toIsometry();
  const Eigen::Vector3d p_B = T_W_B.inverse() * p_W;
  const Eigen::Vector3d head_axis_B(-0.062 + 0.182, 0.0, 0.0);
  s.pan_rad = std::atan2(p_B.y() - head_axis_B.y(), p_B.x() - head_axis_B.x());
  s.tilt_rad = 0.0;
  auto residual = [&](double pan, double tilt) {
    const Eigen::Vector3d p_C = baseToCamera(s.torso_m, pan, tilt).inverse() * p_B;
    return Eigen::Vector2d(std::atan2(p_C.x(), p_C.z()), std::atan2(p_C.y(), p_C.z()));
  };
  constexpr double kStep = 1e-6;
  for (int iter = 0; iter < 20; ++iter) {
    const Eigen::Vector2d r = residual(s.pan_rad, s.tilt_rad);
    if (r.norm() < 1e-10) break;
    Eigen::Matrix2d J;
    J.col(0) = (residual(s.pan_rad + kStep, s.tilt_rad) - r) / kStep;
    J.col(1) = (residual(s.pan_rad, s.tilt_rad + kStep) - r) / kStep;
    const Eigen::Vector2d delta = J.colPivHouseholderQr().solve(-r);
    s.pan_rad += delta.x();
    s.tilt_rad += delta.y();
  }
  const Eigen::Vector3d p_C = baseToCamera(s.torso_m, s.pan_rad, s.tilt_rad).inverse() * p_B;
  const bool in_front = p_C.z() > 0.0;
  const bool centred = std::abs(p_C.x()) < 1e-6 * p_C.z() && std::abs(p_C.y()) < 1e-6 * p_C.z();
  const bool in_limits = s.pan_rad >= limits_.pan_min_rad && s.pan_rad <= limits_.pan_max_rad &&
                         s.tilt_rad >= limits_.tilt_min_rad && s.tilt_rad <= limits_.tilt_max_rad;
  if (!in_front || !centred || !in_limits) return std::nullopt;
  return s;
}

}  // namespace apm::sim
