#include "apm/experiments/vgn_robot_views.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "apm/core/look_at.hpp"

namespace apm::experiments {

const char* vgnViewModeName(VgnViewMode mode) { return mode == VgnViewMode::Vgn ? "vgn" : "robot"; }

VgnViewMode vgnViewModeFromName(const std::string& name) {
  if (name == "vgn") return VgnViewMode::Vgn;
  if (name == "robot") return VgnViewMode::Robot;
  throw std::invalid_argument("view mode: expected vgn or robot, got '" + name + "'");
}

std::string VgnRobotViewConfig::validate() const {
  std::ostringstream err;
  const auto range = [&](double lo, double hi, const char* names) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && lo <= hi))
      err << names << " must satisfy 0 < min <= max; ";
  };
  range(camera_height_min_m, camera_height_max_m, "camera_height_min_m, camera_height_max_m");
  range(distance_min_m, distance_max_m, "distance_min_m, distance_max_m");
  if (!(azimuth_spread_max_rad >= 0.0 && azimuth_spread_max_rad <= std::numbers::pi))
    err << "azimuth_spread_max_rad must be in [0, pi]; ";
  if (!(look_at_jitter_m >= 0.0 && look_at_jitter_m < distance_min_m))
    err << "look_at_jitter_m must be in [0, distance_min_m); ";
  if (!(look_at_height_max_m >= 0.0 && look_at_height_max_m < camera_height_min_m))
    err << "look_at_height_max_m must be in [0, camera_height_min_m); ";
  return err.str();
}

std::vector<Eigen::Isometry3d> drawRobotViews(const VgnRobotViewConfig& config,
                                              const Eigen::Vector3d& table_centre_W,
                                              std::int64_t count, core::Rng& rng) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnRobotViewConfig: " + e);
  const double bearing0 = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double spread = rng.uniform(0.0, config.azimuth_spread_max_rad);
  std::vector<Eigen::Isometry3d> views;
  for (std::int64_t i = 0; i < count; ++i) {
    const double bearing = bearing0 + spread * rng.uniform(-1.0, 1.0);
    const double distance = rng.uniform(config.distance_min_m, config.distance_max_m);
    const double height = rng.uniform(config.camera_height_min_m, config.camera_height_max_m);
    const Eigen::Vector3d target_W =
        table_centre_W + Eigen::Vector3d(rng.uniform(-1.0, 1.0) * config.look_at_jitter_m,
                                         rng.uniform(-1.0, 1.0) * config.look_at_jitter_m,
                                         rng.uniform(0.0, config.look_at_height_max_m));
    const Eigen::Vector3d eye_W(table_centre_W.x() + distance * std::cos(bearing),
                                table_centre_W.y() + distance * std::sin(bearing), height);
    views.push_back(core::lookAtCameraPose(eye_W, target_W));
  }
  return views;
}

}  // namespace apm::experiments
