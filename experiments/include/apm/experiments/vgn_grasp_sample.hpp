#pragma once
// One labelled grasp as the generator stores it, in VGN's frame and units, and the way back to
// the pose our judge executes.
//
// VGN's grasp frame has our axes (core/grasp.hpp: z = approach, y = closing axis, x = y cross z)
// but its origin at the base of the fingers: the fingers reach finger_depth_m along z from it
// (vgn/vis.py draws them over [0, d]; generate_data.py puts the frame [-eps, 1 + eps] * d off the
// surface along the normal). Our G has its origin at the contacts, the tips
// fingertip_past_centre_m past it, so G = VGN frame moved (d - t) along its z.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/gripper_model.hpp"

namespace apm::experiments {

struct VgnGraspSample {
  // VGN frame origin in the workspace frame divided by the grid's voxel size: VGN's dataset
  // columns i, j, k before its loader rounds them (the voxel index is round(pos_voxel)).
  Eigen::Vector3f pos_voxel = Eigen::Vector3f::Zero();
  Eigen::Vector4f quat_wxyz{1.0f, 0.0f, 0.0f, 0.0f};  // R_W'_G, unit (workspace axes = world's)
  float width_m = 0.0f;   // opening after the lift when successful, else the maximum opening
  bool label = false;     // 1: some tried yaw lifted the object
  std::vector<std::uint8_t> yaw_success;  // each tried yaw, 1 = success
  int target_object = 0;  // scene object whose lift the judge checked
};

// T_W_G (our grasp frame, what the judge executes) of a stored grasp. Exactly what the generator
// judged: it stores a candidate's pose in float32 first and judges the pose read back from it.
Eigen::Isometry3d vgnGraspToWorld(const Eigen::Vector3f& pos_voxel,
                                  const Eigen::Vector4f& quat_wxyz,
                                  const Eigen::Vector3d& origin_W, double voxel_m,
                                  const core::GripperModel& gripper);

}  // namespace apm::experiments
