#pragma once
// The observed world the arm must keep clear of, gathered from the perception state once per
// planning step (grasp_executability.hpp):
//  - every observed occupied voxel of the target TSDF (the target's too: the arm must not hit
//    it either; the gripper's own clearance is the detector's);
//  - the table top as a slab of table_thickness_m under the estimated support plane over its
//    observed extent (support_plane.hpp);
//  - the navigation map's occupied voxels within obstacle_radius_m of the target, one box per
//    run of occupied voxels in a column, except where finer data covers the space: inside the
//    TSDF cube, and the table top itself (voxels of the table's extent, grown by one cell, that
//    reach within one map voxel of the plane height: the 8 cm voxels would stand above the real
//    top and block every low grasp).
#include <string>

#include "apm/core/grasp_executability.hpp"
#include "apm/core/perception.hpp"

namespace apm::core {

struct ObservedWorldConfig {
  double table_thickness_m = 0.04;   // slab under the support plane
  double obstacle_radius_m = 1.6;    // navigation obstacles this close to the target (x-y)

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const ObservedWorldConfig&) const = default;
};

[[nodiscard]] ObservedWorld buildObservedWorld(const Perception& perception,
                                               const ObservedWorldConfig& config = {});

}  // namespace apm::core
