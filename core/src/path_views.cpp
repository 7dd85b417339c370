#include "apm/core/path_views.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "apm/core/look_at.hpp"

namespace apm::core {

std::string PathViewConfig::validate() const {
  std::ostringstream err;
  if (every_k_cells < 1) err << "every_k_cells must be >= 1; ";
  if (!(every_distance_m > 0.0) || !std::isfinite(every_distance_m))
    err << "every_distance_m must be positive; ";
  if (!(azimuth_step_rad > 0.0) || !std::isfinite(azimuth_step_rad))
    err << "azimuth_step_rad must be positive; ";
  if (camera_heights_m.empty()) err << "camera_heights_m must not be empty; ";
  for (double h : camera_heights_m)
    if (!std::isfinite(h)) err << "camera_heights_m must be finite; ";
  if (!std::isfinite(camera_forward_m) || !std::isfinite(camera_left_m))
    err << "camera_forward_m and camera_left_m must be finite; ";
  if (!(min_ig_distance_m >= 0.0) || !std::isfinite(min_ig_distance_m))
    err << "min_ig_distance_m must be >= 0; ";
  if (!(min_target_distance_m > 0.0) || !std::isfinite(min_target_distance_m))
    err << "min_target_distance_m must be positive; ";
  return err.str();
}

std::vector<int> sampleViewPositions(const GridPath& path, const Eigen::Vector3d& target_W,
                                     const PathViewConfig& config) {
  std::vector<int> idx;
  const int n = static_cast<int>(path.size());
  if (n == 0) return idx;
  if (config.include_start) idx.push_back(0);
  const auto azimuth = [&](int i) {
    const Eigen::Vector2d d = path.points_W[static_cast<std::size_t>(i)] - target_W.head<2>();
    return std::atan2(d.y(), d.x());
  };
  switch (config.sampling) {
    case ViewSampling::EveryKCells:
      for (int i = config.every_k_cells; i < n - 1; i += config.every_k_cells) idx.push_back(i);
      break;
    case ViewSampling::EveryDistance: {
      double next = config.every_distance_m;
      for (int i = 1; i < n - 1; ++i) {
        const double d = path.distance_m[static_cast<std::size_t>(i)];
        if (d + 1e-12 < next) continue;
        idx.push_back(i);
        while (next <= d + 1e-12) next += config.every_distance_m;
      }
      break;
    }
    case ViewSampling::EveryAzimuthStep: {
      double last = azimuth(0);
      for (int i = 1; i < n - 1; ++i) {
        const double a = azimuth(i);
        if (std::abs(wrapAngle(a - last)) + 1e-12 < config.azimuth_step_rad) continue;
        idx.push_back(i);
        last = a;
      }
      break;
    }
  }
  if (idx.empty() || idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

void viewsAlongPath(const GridPath& path, const Eigen::Vector3d& target_W,
                    const PathViewConfig& config, std::vector<PathView>& out) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("PathViewConfig: " + err);
  out.clear();
  int position = 0;
  for (const int i : sampleViewPositions(path, target_W, config)) {
    const auto si = static_cast<std::size_t>(i);
    const Eigen::Vector2d p = path.points_W[si];
    const Eigen::Vector2d to_target = target_W.head<2>() - p;
    if (to_target.norm() < config.min_target_distance_m) continue;
    const double yaw = std::atan2(to_target.y(), to_target.x());
    const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw)), left(-fwd.y(), fwd.x());
    const Eigen::Vector2d cam = p + config.camera_forward_m * fwd + config.camera_left_m * left;
    // The base faces the target, but the offset camera must still stand in front of it.
    if ((target_W.head<2>() - cam).dot(fwd) < config.min_target_distance_m) continue;
    for (std::size_t h = 0; h < config.camera_heights_m.size(); ++h) {
      PathView v;
      v.T_W_C = lookAtCameraPose({cam.x(), cam.y(), config.camera_heights_m[h]}, target_W);
      v.base_W = Pose2{p.x(), p.y(), yaw};
      v.path_index = i;
      v.position_index = position;
      v.height_index = static_cast<int>(h);
      v.path_distance_m = path.distance_m[si];
      v.ig_distance_m = std::max(v.path_distance_m, config.min_ig_distance_m);
      out.push_back(v);
    }
    ++position;
  }
}

std::vector<PathView> viewsAlongPath(const GridPath& path, const Eigen::Vector3d& target_W,
                                     const PathViewConfig& config) {
  std::vector<PathView> out;
  viewsAlongPath(path, target_W, config, out);
  return out;
}

}  // namespace apm::core
