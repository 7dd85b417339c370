#include "apm/experiments/vgn_grasp_sample.hpp"

namespace apm::experiments {

Eigen::Isometry3d vgnGraspToWorld(const Eigen::Vector3f& pos_voxel,
                                  const Eigen::Vector4f& quat_wxyz,
                                  const Eigen::Vector3d& origin_W, double voxel_m,
                                  const core::GripperModel& gripper) {
  const Eigen::Vector4d q = quat_wxyz.cast<double>();
  Eigen::Isometry3d T_W_vgn = Eigen::Isometry3d::Identity();
  T_W_vgn.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T_W_vgn.translation() = origin_W + voxel_m * pos_voxel.cast<double>();
  const double base_to_contacts_m = gripper.finger_depth_m - gripper.fingertip_past_centre_m;
  return T_W_vgn * Eigen::Translation3d(0.0, 0.0, base_to_contacts_m);
}

}  // namespace apm::experiments
