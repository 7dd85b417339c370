#pragma once
// ActPerMoMa's top-grasp filter (reference actpermoma.py filter_grasps; the baselines keep top
// grasps): a grasp is a top grasp when its approach axis z_G points within max_angle_from_down_rad
// of straight down (the reference: z_G . z_W < -cos(pi/4), i.e. more than 45 deg below the
// horizontal). The TIAGo++ arm cannot reach down over the table from the side it stands at.
#include "apm/core/grasp.hpp"
#include "apm/core/perception.hpp"

namespace apm::core {

// True if g approaches within max_angle_from_down_rad of straight down (0 = never a top grasp).
[[nodiscard]] bool isTopGrasp(const Grasp& g, double max_angle_from_down_rad);

// The detection without its top grasps, as if they had not been detected: detected, stable,
// stable_grasps and stable_to_detected stay consistent (indices renumbered, order kept).
[[nodiscard]] GraspDetection withoutTopGrasps(const GraspDetection& detection,
                                              double max_angle_from_down_rad);

}  // namespace apm::core
