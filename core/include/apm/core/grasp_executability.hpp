#pragma once
// The executability port: whether the robot's arm can take a grasp from a base pose without
// touching what the robot has observed (robot/ implements it with IK and the arm's capsules).
// J_exec (eq. 3) and the arm's activation count only grasps it accepts.
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

// What the robot has observed of the space its arm moves through, as plain geometry (world
// frame): never the simulator's truth.
struct ObservedWorld {
  std::vector<Eigen::Vector3d> occupied_W;  // centres of observed occupied TSDF voxels
  double occupied_radius_m = 0.0;           // each a sphere of this radius (half a voxel)
  std::vector<Aabb> boxes_W;                // navigation-map obstacles and the table slab
};

class GraspExecutability {
 public:
  virtual ~GraspExecutability() = default;
  // True if an arm has an IK solution for grasp T_W_G (VGN convention, grasp.hpp) from `base`
  // whose arm is free of `world`. Deterministic: the same inputs give the same answer.
  [[nodiscard]] virtual bool executable(const Eigen::Isometry3d& T_W_G, const Pose2& base,
                                        const ObservedWorld& world) const = 0;
};

}  // namespace apm::core
