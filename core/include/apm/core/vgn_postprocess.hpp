#pragma once
// VGN's post-processing of the network's volumes into grasps (vgn/detection.py: process() and
// select()), on voxel indices:
//   1. quality smoothed by a Gaussian (sigma 1 voxel; SciPy's gaussian_filter: separable, radius
//      int(4 sigma + 0.5), edges repeat the nearest voxel);
//   2. kept only in the observed surface band: grid > 0.5 is observed free space, 1e-3 < grid < 0.5
//      observed inside; the band is free space dilated twice (6-neighbourhood) without entering
//      the inside (SciPy's binary_dilation with a mask), unobserved voxels included;
//   3. zeroed where the predicted width is outside [min, max];
//   4. zeroed below the quality threshold, then non-maximum suppression: a voxel survives where it
//      equals the maximum of its 4^3 window (offsets -2..+1 per axis, clipped at the edges).
// Every surviving voxel is a grasp, in C order of (i, j, k). VGN's frame convention: the grasp
// position is the voxel index times the voxel size (not the voxel centre) in the grid's frame,
// the orientation the predicted quaternion (x, y, z, w; the gripper's approach along its z axis,
// the fingers closing along its y axis), the width in voxels times the voxel size.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/vgn_network.hpp"

namespace apm::core {

struct VgnPostprocessConfig {
  double quality_sigma_voxels = 1.0;  // Gaussian smoothing of quality; 0 = none
  int surface_band_voxels = 2;        // dilation steps of observed free space
  double min_width_voxels = 1.33;     // 1 cm at 7.5 mm voxels
  double max_width_voxels = 9.33;     // 7 cm
  double quality_threshold = 0.90;    // VGN's select() default; the policy's q_th may differ
  int nms_window_voxels = 4;          // edge of the non-maximum-suppression window
  [[nodiscard]] std::string validate() const;  // empty when usable, else the fields named
  bool operator==(const VgnPostprocessConfig&) const = default;
};

struct VgnVoxelGrasp {
  Eigen::Vector3i voxel;        // (i, j, k) in the 40^3 grid
  Eigen::Quaternionf rotation;  // normalised
  float width_voxels = 0.0f;
  float quality = 0.0f;         // smoothed quality
};

// The grasp VGN's outputs give at a voxel (rotation normalised), with the given quality.
[[nodiscard]] VgnVoxelGrasp vgnVoxelGraspAt(const VgnOutput& output, const Eigen::Vector3i& voxel,
                                            float quality);

// Steps 1-3 (VGN's process()): the masked, smoothed quality volume. grid and volumes 40^3.
[[nodiscard]] std::vector<float> vgnProcessQuality(const std::vector<float>& grid,
                                                   const VgnOutput& output,
                                                   const VgnPostprocessConfig& config = {});
// Step 4 (VGN's select()) on a processed quality volume.
[[nodiscard]] std::vector<VgnVoxelGrasp> vgnSelectGrasps(const std::vector<float>& quality,
                                                         const VgnOutput& output,
                                                         const VgnPostprocessConfig& config = {});
// Both; throws std::invalid_argument for wrong sizes or a bad config.
[[nodiscard]] std::vector<VgnVoxelGrasp> vgnDetectGrasps(const std::vector<float>& grid,
                                                         const VgnOutput& output,
                                                         const VgnPostprocessConfig& config = {});

// The grasp's pose in the grid's frame (VGN's from_voxel_coordinates: translation = index * voxel).
[[nodiscard]] Eigen::Isometry3d vgnGraspPose_G(const VgnVoxelGrasp& grasp, double voxel_m);

}  // namespace apm::core
