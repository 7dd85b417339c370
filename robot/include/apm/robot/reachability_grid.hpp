#pragma once
// The 6D binning of a gripper pose relative to base_footprint used by the reachability map
// (Jauhri et al.): 0.05 m cells in x, y, z and pi/8 bins of the intrinsic XYZ Euler angles,
// roll and yaw over [-pi, pi) (16 bins), pitch over [-pi/2, pi/2] (8 bins).
// A cell is (voxel, orientation): voxel = (ix * ny + iy) * nz + iz,
// orientation = (iroll * n_pitch + ipitch) * n_yaw + iyaw.
#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct ReachabilityGridSpec {
  double position_resolution_m = 0.05;
  Eigen::Vector3d min_m{-1.2, -0.6, -0.35};  // left arm; the right arm's y range is mirrored
  std::array<int, 3> position_bins{48, 39, 49};  // x to 1.2, y to 1.35, z to 2.1
  std::array<int, 3> angle_bins{16, 8, 16};       // roll, pitch, yaw (pi/8 each)

  // The reference ranges for an arm: right = left mirrored in y.
  static ReachabilityGridSpec forArm(Arm arm);

  [[nodiscard]] std::uint32_t voxelCount() const;
  [[nodiscard]] std::uint32_t orientationCount() const;
  // false when the pose lies outside the grid.
  [[nodiscard]] bool locate(const Eigen::Isometry3d& T_B_G, std::uint32_t& voxel,
                            std::uint32_t& orientation) const;
  // The pose at the centre of a cell.
  [[nodiscard]] Eigen::Isometry3d cellCentre(std::uint32_t voxel, std::uint32_t orientation) const;
  [[nodiscard]] Eigen::Vector3d voxelCentre(std::uint32_t voxel) const;
  // Empty when usable, otherwise what is wrong.
  [[nodiscard]] std::string validate() const;
  bool operator==(const ReachabilityGridSpec&) const = default;
};

// Intrinsic XYZ Euler angles of R = Rx(roll) Ry(pitch) Rz(yaw); pitch in [-pi/2, pi/2].
Eigen::Vector3d eulerXyzFromRotation(const Eigen::Matrix3d& R);
Eigen::Matrix3d rotationFromEulerXyz(const Eigen::Vector3d& roll_pitch_yaw_rad);

}  // namespace apm::robot
