#include "apm/core/top_grasp_filter.hpp"

#include <cmath>

namespace apm::core {

bool isTopGrasp(const Grasp& g, double max_angle_from_down_rad) {
  if (!(max_angle_from_down_rad > 0.0)) return false;
  const double approach_z = g.T_W_G.linear().col(2).z();  // z_G . z_W
  return approach_z < -std::cos(max_angle_from_down_rad);
}

std::vector<Grasp> withoutTopGrasps(std::vector<Grasp> grasps, double max_angle_from_down_rad) {
  std::erase_if(grasps, [&](const Grasp& g) { return isTopGrasp(g, max_angle_from_down_rad); });
  return grasps;
}

}  // namespace apm::core
