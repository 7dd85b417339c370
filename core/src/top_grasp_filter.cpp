#include "apm/core/top_grasp_filter.hpp"

#include <cmath>
#include <vector>

namespace apm::core {

bool isTopGrasp(const Grasp& g, double max_angle_from_down_rad) {
  if (!(max_angle_from_down_rad > 0.0)) return false;
  const double approach_z = g.T_W_G.linear().col(2).z();  // z_G . z_W
  return approach_z < -std::cos(max_angle_from_down_rad);
}

GraspDetection withoutTopGrasps(const GraspDetection& detection, double max_angle_from_down_rad) {
  GraspDetection out;
  out.time_ms = detection.time_ms;
  std::vector<int> new_index(detection.detected.size(), -1);
  for (std::size_t i = 0; i < detection.detected.size(); ++i) {
    if (isTopGrasp(detection.detected[i], max_angle_from_down_rad)) continue;
    new_index[i] = static_cast<int>(out.detected.size());
    out.detected.push_back(detection.detected[i]);
    out.stable.push_back(i < detection.stable.size() && detection.stable[i]);
  }
  for (std::size_t k = 0; k < detection.stable_grasps.size(); ++k) {
    if (isTopGrasp(detection.stable_grasps[k], max_angle_from_down_rad)) continue;
    const int was = detection.stable_to_detected[k];
    out.stable_grasps.push_back(detection.stable_grasps[k]);
    out.stable_to_detected.push_back(was >= 0 ? new_index[static_cast<std::size_t>(was)] : -1);
  }
  return out;
}

}  // namespace apm::core
