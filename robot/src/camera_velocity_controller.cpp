#include "apm/robot/camera_velocity_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>

#include "apm/robot/ik_solver.hpp"

namespace apm::robot {

std::string CameraVelocityControllerConfig::validate() const {
  std::ostringstream err;
  if (!(max_base_linear_mps > 0.0)) err << "max_base_linear_mps must be positive; ";
  if (!(max_base_angular_radps > 0.0)) err << "max_base_angular_radps must be positive; ";
  if (!(max_torso_mps > 0.0)) err << "max_torso_mps must be positive; ";
  if (!(max_head_radps > 0.0)) err << "max_head_radps must be positive; ";
  if (!(position_gain_per_s > 0.0) || !(orientation_gain_per_s > 0.0)) err << "gains must be positive; ";
  if (!(orientation_weight_m > 0.0)) err << "orientation_weight_m must be positive; ";
  if (!(damping >= 0.0)) err << "damping must be >= 0; ";
  if (!(pan_centering_gain_per_s >= 0.0)) err << "pan_centering_gain_per_s must be >= 0; ";
  return err.str();
}

CameraVelocityController::CameraVelocityController(const TiagoModel& model,
                                                   CameraVelocityControllerConfig config)
    : model_(&model), config_(config) {}

HeadBaseVelocity CameraVelocityController::command(const HeadBaseState& state,
                                                   const Eigen::Isometry3d& T_W_C_target) const {
  const Eigen::Isometry3d T_W_B = state.base.toIsometry();
  JointVector q(kHeadDof);
  q << state.torso_m, state.pan_rad, state.tilt_rad;
  Eigen::Isometry3d T_B_C;
  Jacobian J_head;
  model_->headChain().forwardWithJacobian(q, T_B_C, J_head);
  const Eigen::Isometry3d T_W_C = T_W_B * T_B_C;
  const Eigen::Matrix3d R_W_B = T_W_B.linear();

  // Columns: vx, vy (base frame), wz, torso, pan, tilt; rows: camera linear, angular (world).
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.block<3, 1>(0, 0) = R_W_B.col(0);
  J.block<3, 1>(0, 1) = R_W_B.col(1);
  const Eigen::Vector3d lever = T_W_C.translation() - T_W_B.translation();
  J.block<3, 1>(0, 2) = Eigen::Vector3d::UnitZ().cross(lever);
  J.block<3, 1>(3, 2) = Eigen::Vector3d::UnitZ();
  J.block<3, 3>(0, 3) = R_W_B * J_head.topRows<3>();
  J.block<3, 3>(3, 3) = R_W_B * J_head.bottomRows<3>();

  const Eigen::Matrix<double, 6, 1> e = poseError(T_W_C, T_W_C_target);
  Eigen::Matrix<double, 6, 1> v_des;
  v_des << config_.position_gain_per_s * e.head<3>(), config_.orientation_gain_per_s * e.tail<3>();
  Eigen::Matrix<double, 6, 1> w;
  w << 1, 1, 1, config_.orientation_weight_m, config_.orientation_weight_m, config_.orientation_weight_m;
  const Eigen::Matrix<double, 6, 6> Jw = w.asDiagonal() * J;
  Eigen::Matrix<double, 6, 6> A = Jw * Jw.transpose();
  A.diagonal().array() += config_.damping;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
  Eigen::Matrix<double, 6, 1> qdot = Jw.transpose() * ldlt.solve(w.cwiseProduct(v_des));
  if (config_.pan_centering_gain_per_s > 0.0) {
    // Secondary task in the (damped) null space of the camera task: N = I - J+ J.
    const Eigen::Matrix<double, 6, 6> J_pinv = Jw.transpose() * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
    const Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Identity() - J_pinv * Jw;
    Eigen::Matrix<double, 6, 1> secondary = Eigen::Matrix<double, 6, 1>::Zero();
    secondary[4] = -config_.pan_centering_gain_per_s * state.pan_rad;
    qdot += N * secondary;
  }

  // Uniform scaling keeps the camera moving along the commanded direction.
  const double bounds[6] = {config_.max_base_linear_mps, config_.max_base_linear_mps,
                            config_.max_base_angular_radps, config_.max_torso_mps,
                            config_.max_head_radps, config_.max_head_radps};
  double scale = 1.0;
  for (int i = 0; i < 6; ++i)
    if (std::abs(qdot[i]) > bounds[i]) scale = std::min(scale, bounds[i] / std::abs(qdot[i]));
  const Eigen::Matrix<double, 6, 1> v = scale * qdot;
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

HeadBaseState CameraVelocityController::integrate(const HeadBaseState& state,
                                                  const HeadBaseVelocity& v, double dt_s) const {
  HeadBaseState next = state;
  // Exact for constant body rates over dt would need the SE(2) exponential; the midpoint yaw is
  // close enough at control rates.
  const double yaw_mid = state.base.yaw_rad + 0.5 * v.wz_radps * dt_s;
  next.base.x_m += (std::cos(yaw_mid) * v.vx_mps - std::sin(yaw_mid) * v.vy_mps) * dt_s;
  next.base.y_m += (std::sin(yaw_mid) * v.vx_mps + std::cos(yaw_mid) * v.vy_mps) * dt_s;
  next.base.yaw_rad = core::wrapAngle(state.base.yaw_rad + v.wz_radps * dt_s);
  const auto& j = model_->headChain().joints();
  next.torso_m = std::clamp(state.torso_m + v.torso_mps * dt_s, j[0].lower, j[0].upper);
  next.pan_rad = std::clamp(state.pan_rad + v.pan_radps * dt_s, j[1].lower, j[1].upper);
  next.tilt_rad = std::clamp(state.tilt_rad + v.tilt_radps * dt_s, j[2].lower, j[2].upper);
  return next;
}

}  // namespace apm::robot
