#pragma once
// The top-grasp filter (the authors' actpermoma.py filter_grasps): a grasp is a top grasp when its
// approach axis z_G points within max_angle_from_down_rad of straight down (the authors':
// z_G . z_W < -cos(pi/4), i.e. more than 45 deg below the horizontal). Perception applies it to
// every policy's detections when its config says so (PerceptionConfig::top_grasp_max_angle_rad):
// the episode's grasp rule decides which policies drop top grasps.
#include <vector>

#include "apm/core/grasp.hpp"

namespace apm::core {

// True if g approaches within max_angle_from_down_rad of straight down (0 = never a top grasp).
[[nodiscard]] bool isTopGrasp(const Grasp& g, double max_angle_from_down_rad);

// The grasps without their top grasps, order kept.
[[nodiscard]] std::vector<Grasp> withoutTopGrasps(std::vector<Grasp> grasps,
                                                  double max_angle_from_down_rad);

}  // namespace apm::core
