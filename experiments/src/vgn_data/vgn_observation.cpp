#include "apm/experiments/vgn_observation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "apm/core/look_at.hpp"

namespace apm::experiments {

std::vector<Eigen::Isometry3d> drawVgnViews(const VgnDataConfig& config,
                                            const Eigen::Vector3d& origin_W, core::Rng& rng) {
  const auto n = rng.uniformInt(1, config.max_views);
  return drawVgnViewsOfCount(config, origin_W, n, rng);
}

std::vector<Eigen::Isometry3d> drawVgnViewsOfCount(const VgnDataConfig& config,
                                                   const Eigen::Vector3d& origin_W,
                                                   std::int64_t count, core::Rng& rng) {
  const double s = config.workspace_size_m;
  const Eigen::Vector3d centre_W = origin_W + Eigen::Vector3d(0.5 * s, 0.5 * s, 0.0);
  if (config.view_mode == VgnViewMode::Robot)
    return drawRobotViews(config.robot_views,
                          centre_W + Eigen::Vector3d(0.0, 0.0, config.plane_height_m), count, rng);
  std::vector<Eigen::Isometry3d> views;
  for (std::int64_t i = 0; i < count; ++i) {
    const double r = rng.uniform(config.view_radius_min_factor, config.view_radius_max_factor) * s;
    const double theta =
        std::max(config.view_min_polar_rad, rng.uniform(0.0, config.view_max_polar_rad));
    const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector3d eye_W =
        centre_W + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                       std::sin(theta) * std::sin(phi), std::cos(theta));
    views.push_back(core::lookAtCameraPose(eye_W, centre_W));
  }
  return views;
}

namespace {

core::TsdfVolume workspaceVolume(const VgnDataConfig& config, int resolution,
                                 const Eigen::Vector3d& origin_W) {
  core::TsdfVolumeConfig c;
  c.size_m = config.workspace_size_m;
  c.resolution = resolution;
  c.truncation_m = 4.0 * config.workspace_size_m / resolution;
  return core::TsdfVolume(c, origin_W);
}

}  // namespace

VgnObservation observeVgnScene(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                               const std::vector<Eigen::Isometry3d>& views_T_W_C,
                               sim::DepthRenderer& renderer, const sim::ObjectCatalog& catalog) {
  if (!(renderer.camera() == config.camera))
    throw std::invalid_argument("observeVgnScene: the renderer's camera is not config.camera");
  VgnObservation obs{workspaceVolume(config, config.grid_resolution, ws.origin_W),
                     workspaceVolume(config, config.cloud_resolution, ws.origin_W)};
  renderer.setScene(sim::sceneWorldMesh(ws.scene, catalog, true));
  for (const Eigen::Isometry3d& T_W_C : views_T_W_C) {
    const core::DepthImage depth = renderer.render(T_W_C);
    obs.grid.integrate(depth, config.camera.intrinsics, T_W_C);
    obs.fine.integrate(depth, config.camera.intrinsics, T_W_C);
  }
  return obs;
}

}  // namespace apm::experiments
