#pragma once
// VGN's observation of a scene: n random cameras on a sphere section around the workspace's
// bottom centre, looking at it (generate_data.py: render_images), their depth images integrated
// into two TSDFs of the workspace cube: the network's grid (grid_resolution, truncation 4
// voxels) and the fine one whose surface the grasp points are drawn from (cloud_resolution,
// truncation 4 of its voxels), as VGN's TSDFVolume sets sdf_trunc.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/random.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_workspace_scene.hpp"
#include "apm/sim/depth_renderer.hpp"

namespace apm::experiments {

// n uniform in [1, max_views]; radius, polar angle and azimuth as vgn_data_config.hpp says.
std::vector<Eigen::Isometry3d> drawVgnViews(const VgnDataConfig& config,
                                            const Eigen::Vector3d& origin_W, core::Rng& rng);
// Exactly `count` such views (the evaluation's fixed view counts); drawVgnViews draws n, then these.
std::vector<Eigen::Isometry3d> drawVgnViewsOfCount(const VgnDataConfig& config,
                                                   const Eigen::Vector3d& origin_W,
                                                   std::int64_t count, core::Rng& rng);

struct VgnObservation {
  core::TsdfVolume grid;
  core::TsdfVolume fine;
};

// Renders the scene (floor included) from every view with `renderer` (whose camera must be
// config.camera, else std::invalid_argument) and integrates both volumes.
VgnObservation observeVgnScene(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                               const std::vector<Eigen::Isometry3d>& views_T_W_C,
                               sim::DepthRenderer& renderer,
                               const sim::ObjectCatalog& catalog = sim::ycbCatalog());

}  // namespace apm::experiments
