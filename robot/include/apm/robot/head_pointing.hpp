#pragma once
// Head pointing: the pan/tilt that put a world point at the head camera's principal point.
// The optical centre is offset from both head axes (about 9 cm forward, 8 cm up, 2 cm left of the
// tilt axis), so the angles are solved numerically (Gauss-Newton on the pixel error) rather than
// from the atan2 of the target direction alone.
#include <string>

#include <Eigen/Core>

#include "apm/core/camera.hpp"
#include "apm/core/pose2.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct HeadPointingConfig {
  core::CameraIntrinsics intrinsics;  // reference sim camera (320x240, fx 230.5)
  double converged_px = 0.01;         // iterations stop below this centre error
  double success_tolerance_px = 0.5;  // success: the target within this of (cx, cy)
  int max_iterations = 30;
  double min_distance_m = 0.15;  // closer targets are refused (the axis offsets dominate)
};

enum class HeadPointingStatus {
  Success,
  OutOfRange,  // the angles needed exceed the joint limits; result holds the clamped best effort
  TooClose,    // target within min_distance_m of the camera
  NotConverged,
};
const char* toString(HeadPointingStatus status);

struct HeadPointingResult {
  HeadPointingStatus status = HeadPointingStatus::NotConverged;
  std::string reason;  // empty on success
  double pan_rad = 0.0;   // always within limits
  double tilt_rad = 0.0;
  double centre_error_px = 0.0;  // distance of the target's projection from (cx, cy)
  [[nodiscard]] bool ok() const { return status == HeadPointingStatus::Success; }
};

// base, torso_m: the robot's current base pose and torso height; p_W: the point to look at.
HeadPointingResult pointHead(const TiagoModel& model, const core::Pose2& base, double torso_m,
                             const Eigen::Vector3d& p_W, const HeadPointingConfig& config = {});

}  // namespace apm::robot
