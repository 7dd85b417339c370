#include "apm/experiments/vgn_grasp_sample.hpp"

#include "apm/core/vgn_grasp_detector.hpp"

namespace apm::experiments {

Eigen::Isometry3d vgnGraspToWorld(const Eigen::Vector3f& pos_voxel,
                                  const Eigen::Vector4f& quat_wxyz,
                                  const Eigen::Vector3d& origin_W, double voxel_m,
                                  const core::GripperModel& gripper) {
  const Eigen::Vector4d q = quat_wxyz.cast<double>();
  Eigen::Isometry3d T_W_vgn = Eigen::Isometry3d::Identity();
  T_W_vgn.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T_W_vgn.translation() = origin_W + voxel_m * pos_voxel.cast<double>();
  return core::vgnFingerBaseToGrasp(T_W_vgn, gripper);
}

}  // namespace apm::experiments
