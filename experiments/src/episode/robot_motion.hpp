#pragma once
// Executes a policy's Move: the simulated TIAGo++ drives its base, torso and head with the bounded
// resolved-rate controller (robot/camera_velocity_controller) toward the camera pose that stands at
// the decided base pose and looks at the target, in fixed control ticks until it has arrived or
// the per-step time runs out. The base's travelled path is what d_total sums.
#include <string>

#include <Eigen/Core>

#include "apm/core/pose2.hpp"
#include "apm/robot/camera_velocity_controller.hpp"
#include "apm/robot/head_pointing.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::experiments {

struct RobotMotionConfig {
  double torso_m = 0.28;            // camera at 1.35 m (1.0665 + torso), the reference's height
  double control_dt_s = 0.05;       // 20 Hz control ticks
  double max_step_time_s = 10.0;    // per decision; a 0.3 m step takes about 1-2 s
  double arrived_position_m = 0.005;  // camera within this of its target ...
  double arrived_angle_rad = 0.01;    // ... and this in orientation
  robot::CameraVelocityControllerConfig controller;  // bounded base/torso/head rates
  [[nodiscard]] std::string validate() const;
};

struct MotionResult {
  robot::HeadBaseState state;    // where the robot ended
  double base_distance_m = 0.0;  // xy path length of the base over the motion
  double time_s = 0.0;           // simulated time taken
  bool arrived = false;
  std::string detail;            // why it did not arrive (head pointing, time)
};

class RobotMotion {
 public:
  RobotMotion(const robot::TiagoModel& model, RobotMotionConfig config);

  // The state at rest at `base`, torso at its nominal height, head pointed at look_at_W.
  [[nodiscard]] robot::HeadBaseState restingState(const core::Pose2& base,
                                                  const Eigen::Vector3d& look_at_W) const;
  // Drives from `from` to rest at `base` looking at look_at_W.
  [[nodiscard]] MotionResult moveTo(const robot::HeadBaseState& from, const core::Pose2& base,
                                    const Eigen::Vector3d& look_at_W) const;
  [[nodiscard]] Eigen::Isometry3d cameraPose(const robot::HeadBaseState& s) const;
  [[nodiscard]] const RobotMotionConfig& config() const { return config_; }

 private:
  const robot::TiagoModel* model_;
  RobotMotionConfig config_;
  robot::CameraVelocityController controller_;
};

}  // namespace apm::experiments
