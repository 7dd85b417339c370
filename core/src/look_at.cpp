#include "apm/core/look_at.hpp"

#include <stdexcept>

namespace apm::core {

Eigen::Isometry3d lookAtCameraPose(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W) {
  const Eigen::Vector3d forward = target_W - eye_W;
  if (forward.norm() < 1e-9) throw std::invalid_argument("lookAtCameraPose: eye equals target");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d right = z.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) throw std::invalid_argument("lookAtCameraPose: vertical view");
  const Eigen::Vector3d x = right.normalized();
  const Eigen::Vector3d y = z.cross(x);  // points down for a level camera
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye_W;
  return T;
}

}  // namespace apm::core
