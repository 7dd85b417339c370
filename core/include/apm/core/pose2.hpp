#pragma once
// A planar pose in SE(2): the robot base on the floor (world z up).
#include <Eigen/Geometry>

namespace apm::core {

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  // T_W_B: maps base-frame points to world points; the base frame sits on the floor (z = 0).
  [[nodiscard]] Eigen::Isometry3d toIsometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
    return T;
  }
  [[nodiscard]] Eigen::Vector2d position() const { return {x_m, y_m}; }
  bool operator==(const Pose2&) const = default;
};

// Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

}  // namespace apm::core
