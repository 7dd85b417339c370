#include "robot_motion.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace apm::experiments {

std::string RobotMotionConfig::validate() const {
  std::string err;
  if (!(torso_m >= 0.0 && torso_m <= 0.35)) err += "torso_m must be in [0, 0.35]; ";
  if (!(control_dt_s > 0.0 && control_dt_s <= 1.0)) err += "control_dt_s must be in (0, 1]; ";
  if (!(max_step_time_s > 0.0 && max_step_time_s <= 600.0))
    err += "max_step_time_s must be in (0, 600]; ";
  if (!(arrived_position_m > 0.0)) err += "arrived_position_m must be > 0; ";
  if (!(arrived_angle_rad > 0.0)) err += "arrived_angle_rad must be > 0; ";
  if (const auto e = controller.validate(); !e.empty()) err += "controller: " + e;
  return err;
}

RobotMotion::RobotMotion(const robot::TiagoModel& model, RobotMotionConfig config)
    : model_(&model), config_(std::move(config)), controller_(model, config_.controller) {
  if (const auto err = config_.validate(); !err.empty())
    throw std::invalid_argument("RobotMotionConfig: " + err);
}

Eigen::Isometry3d RobotMotion::cameraPose(const robot::HeadBaseState& s) const {
  return model_->T_W_C(s.base, s.torso_m, s.pan_rad, s.tilt_rad);
}

robot::HeadBaseState RobotMotion::restingState(const core::Pose2& base,
                                               const Eigen::Vector3d& look_at_W) const {
  robot::HeadBaseState s;
  s.base = base;
  s.torso_m = config_.torso_m;
  // A target out of the head's range keeps the clamped best effort: the camera still looks
  // as close to it as the joints allow, which is what the real robot would do.
  const auto pointed = robot::pointHead(*model_, base, s.torso_m, look_at_W);
  s.pan_rad = pointed.pan_rad;
  s.tilt_rad = pointed.tilt_rad;
  return s;
}

MotionResult RobotMotion::moveTo(const robot::HeadBaseState& from, const core::Pose2& base,
                                 const Eigen::Vector3d& look_at_W) const {
  const robot::HeadBaseState goal = restingState(base, look_at_W);
  const Eigen::Isometry3d T_W_C_goal = cameraPose(goal);
  MotionResult r;
  r.state = from;
  const int max_ticks = static_cast<int>(std::ceil(config_.max_step_time_s / config_.control_dt_s));
  for (int tick = 0; tick <= max_ticks; ++tick) {
    const Eigen::Isometry3d T_W_C = cameraPose(r.state);
    const double dp = (T_W_C.translation() - T_W_C_goal.translation()).norm();
    const double da = Eigen::AngleAxisd(T_W_C.linear().transpose() * T_W_C_goal.linear()).angle();
    if (dp < config_.arrived_position_m && da < config_.arrived_angle_rad) {
      r.arrived = true;
      break;
    }
    if (tick == max_ticks) break;
    const robot::HeadBaseState next = controller_.step(r.state, T_W_C_goal, config_.control_dt_s);
    r.base_distance_m += (next.base.position() - r.state.base.position()).norm();
    r.state = next;
    r.time_s += config_.control_dt_s;
  }
  if (!r.arrived) r.detail = "camera did not reach its pose within " +
                             std::to_string(config_.max_step_time_s) + " s";
  return r;
}

}  // namespace apm::experiments
