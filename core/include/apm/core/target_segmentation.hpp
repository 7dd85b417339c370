#pragma once
// Which observed surface in the target TSDF belongs to the target, from observation only.
//
// The TSDF cube (0.3 m) sits 1 cm above the objects' resting height, so the table is outside it
// and every object standing on the table is its own island of observed occupied voxels (observed,
// TSDF < 0: the band behind each seen surface). Those islands are 26-connected components. The
// planner knows a rough target box (the reference widens the true box by 4 cm in x and y and
// 10 cm on top; ours by 5 cm, shifted by up to 2 cm); a neighbour can reach into that margin,
// even wholly when it is thin, but the target fills the box's middle: the target is the one
// component with the most voxels inside the box. Other components inside the box are not taken
// even when they might be a piece of the target whose link to the rest went unseen (a handle):
// no rule from the box alone tells such a piece from a thin neighbour in the margin, and a lost
// grasp costs less than a grasp closing on the wrong object. Components of fewer than
// min_component_voxels are noise and never the target.
#include <cstdint>
#include <string>
#include <vector>

#include "apm/core/aabb.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

struct TargetSegmentationConfig {
  int min_component_voxels = 4;    // smaller components are noise

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const TargetSegmentationConfig&) const = default;
};

// Per voxel (TsdfVolume::index layout): 1 if the voxel is observed occupied and part of the
// target component, else 0. All zero when no component reaches into the box.
[[nodiscard]] std::vector<std::uint8_t> segmentTarget(const TsdfVolume& tsdf,
                                                      const Aabb& rough_target_W,
                                                      const TargetSegmentationConfig& config = {});

}  // namespace apm::core
