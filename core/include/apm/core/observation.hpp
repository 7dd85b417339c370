#pragma once
// What a policy receives each step: one depth image, its camera and the base pose.
#include <Eigen/Geometry>

#include "apm/core/camera.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

struct Observation {
  DepthImage depth;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();  // optical frame -> world
  Pose2 base;                                               // base_footprint in world
  double stamp_s = 0.0;  // when the image was taken (robot clock; simulated time in the simulator)
};

}  // namespace apm::core
