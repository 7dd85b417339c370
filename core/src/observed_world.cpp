#include "apm/core/observed_world.hpp"

#include <cmath>

namespace apm::core {

std::string ObservedWorldConfig::validate() const {
  std::string err;
  if (!(table_thickness_m > 0.0) || !std::isfinite(table_thickness_m)) err += "table_thickness_m ";
  if (!(obstacle_radius_m >= 0.0) || !std::isfinite(obstacle_radius_m)) err += "obstacle_radius_m ";
  return err;
}

namespace {

void addOccupiedVoxels(const TsdfVolume& tsdf, ObservedWorld& world) {
  const int r = tsdf.resolution();
  const auto& w = tsdf.weightData();
  const auto& f = tsdf.tsdfData();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      for (int k = 0; k < r; ++k) {
        const std::size_t n = tsdf.index(i, j, k);
        if (w[n] > 0.0f && f[n] < 0.0f) world.occupied_W.push_back(tsdf.voxelCentre_W(i, j, k));
      }
  world.occupied_radius_m = 0.5 * tsdf.voxelSize_m();
}

// Whether a navigation voxel box is covered by finer data (see the header).
bool coveredByFinerData(const Aabb& voxel, const Aabb& tsdf_box, const std::optional<SupportPlane>& plane,
                        double cell_m, double voxel_z_m) {
  if (tsdf_box.contains(voxel.center())) return true;
  if (!plane) return false;
  const Eigen::Vector2d c = voxel.center().head<2>();
  const bool over_table = (c.array() >= plane->min_xy_m.array() - cell_m).all() &&
                          (c.array() <= plane->max_xy_m.array() + cell_m).all();
  return over_table && voxel.max_m.z() >= plane->height_m - voxel_z_m &&
         voxel.min_m.z() <= plane->height_m + voxel_z_m;
}

void addNavigationObstacles(const Perception& perception, const std::optional<SupportPlane>& plane,
                            const ObservedWorldConfig& config, ObservedWorld& world) {
  const NavigationMap& nav = perception.navigationMap();
  const NavigationMapConfig& nc = nav.config();
  const Eigen::Vector3d origin = nav.gridOrigin_W();
  const TsdfVolume& tsdf = perception.tsdf();
  const Aabb tsdf_box{tsdf.origin_W(), tsdf.origin_W() + Eigen::Vector3d::Constant(tsdf.config().size_m)};
  const Eigen::Vector2d target_xy = perception.targetCentre_W().head<2>();
  for (int ix = 0; ix < nav.nx(); ++ix)
    for (int iy = 0; iy < nav.ny(); ++iy) {
      const Eigen::Vector2d lo = origin.head<2>() + nc.cell_m * Eigen::Vector2d(ix, iy);
      if ((lo + Eigen::Vector2d::Constant(0.5 * nc.cell_m) - target_xy).norm() > config.obstacle_radius_m)
        continue;
      Aabb run;
      bool open = false;
      for (int iz = 0; iz <= nav.nz(); ++iz) {
        Aabb voxel{{lo.x(), lo.y(), origin.z() + iz * nc.voxel_z_m},
                   {lo.x() + nc.cell_m, lo.y() + nc.cell_m, origin.z() + (iz + 1) * nc.voxel_z_m}};
        const double zc = voxel.center().z();
        const bool occupied = iz < nav.nz() && zc >= nc.min_obstacle_z_m && zc <= nc.max_obstacle_z_m &&
                              nav.logOdds(ix, iy, iz) > nc.occupied_log_odds &&
                              !coveredByFinerData(voxel, tsdf_box, plane, nc.cell_m, nc.voxel_z_m);
        if (occupied && open) run.max_m = voxel.max_m;
        if (occupied && !open) run = voxel;
        if (!occupied && open) world.boxes_W.push_back(run);
        open = occupied;
      }
    }
}

}  // namespace

ObservedWorld buildObservedWorld(const Perception& perception, const ObservedWorldConfig& config) {
  ObservedWorld world;
  addOccupiedVoxels(perception.tsdf(), world);
  const std::optional<SupportPlane> plane = perception.supportPlane();
  if (plane)
    world.boxes_W.push_back({{plane->min_xy_m.x(), plane->min_xy_m.y(), plane->height_m - config.table_thickness_m},
                             {plane->max_xy_m.x(), plane->max_xy_m.y(), plane->height_m}});
  addNavigationObstacles(perception, plane, config, world);
  return world;
}

}  // namespace apm::core
