#pragma once
// A 6-DOF parallel-jaw grasp in VGN's convention (the detector contract the paper uses).
//
// Grasp frame G: origin at the grasp centre, the midpoint of the two finger contacts (the finger
// tips reach GripperModel::fingertip_past_centre_m beyond it along z); z = approach direction
// (from the gripper into the object); y = closing axis (the fingers move along +-y); x = y cross z.
// Robot adapters convert to their own gripper frames (TIAGo++'s grasping frame has x = approach
// and y = closing, so its axes in G are x_T = z_G, y_T = y_G, z_T = -x_G).
#include <Eigen/Geometry>

namespace apm::core {

struct Grasp {
  Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
  double quality = 0.0;   // in [0, 1]
  double width_m = 0.0;   // opening needed, <= the gripper's maximum
  Eigen::Vector3i voxel = Eigen::Vector3i::Zero();  // TSDF voxel it was predicted for (stability)
};

}  // namespace apm::core
