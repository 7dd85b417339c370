#include "apm/robot/tiago_reachability.hpp"

namespace apm::robot {

Eigen::Matrix3d tiagoFromVgnGraspRotation() {
  Eigen::Matrix3d R_G_T;
  R_G_T.col(0) = Eigen::Vector3d::UnitZ();   // approach
  R_G_T.col(1) = Eigen::Vector3d::UnitY();   // closing
  R_G_T.col(2) = -Eigen::Vector3d::UnitX();
  return R_G_T;
}

double TiagoReachability::score(const Eigen::Isometry3d& T_W_G, const core::Pose2& base) const {
  static const Eigen::Matrix3d R_G_T = tiagoFromVgnGraspRotation();
  Eigen::Isometry3d T_W_T = T_W_G;
  T_W_T.linear() = T_W_G.linear() * R_G_T;
  return map_->queryBest(T_W_T, base);
}

}  // namespace apm::robot
