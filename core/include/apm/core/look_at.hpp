#pragma once
// Camera poses that look at a point with a level horizon (optical x axis horizontal), as the
// reference's virtual views and the look-at views along candidate paths are built.
#include <Eigen/Geometry>

namespace apm::core {

// T_W_C with optical z from eye_W towards target_W, x horizontal (right), y down.
// Throws std::invalid_argument if eye and target coincide or the view is exactly vertical.
Eigen::Isometry3d lookAtCameraPose(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W);

}  // namespace apm::core
