#include "apm/experiments/vgn_data_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apm::experiments {

const char* vgnSceneKindName(VgnSceneKind kind) {
  return kind == VgnSceneKind::Pile ? "pile" : "packed";
}

VgnSceneKind vgnSceneKindFromName(const std::string& name) {
  if (name == "pile") return VgnSceneKind::Pile;
  if (name == "packed") return VgnSceneKind::Packed;
  throw std::invalid_argument("scene kind: expected pile or packed, got '" + name + "'");
}

void VgnDataConfig::useRobotViews() {
  view_mode = VgnViewMode::Robot;
  camera = core::CameraConfig{};
  max_views = 30;
}

std::string VgnDataConfig::validate() const {
  std::ostringstream err;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) err << name << " must be positive; ";
  };
  const auto nonNegative = [&](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) err << name << " must be >= 0; ";
  };
  const auto atLeast = [&](int v, int lo, const char* name) {
    if (v < lo) err << name << " must be >= " << lo << "; ";
  };
  positive(workspace_size_m, "workspace_size_m");
  atLeast(grid_resolution, 2, "grid_resolution");
  atLeast(cloud_resolution, 2, "cloud_resolution");
  if (!(plane_height_m >= 0.0 && plane_height_m < workspace_size_m))
    err << "plane_height_m must be in [0, workspace_size_m); ";
  positive(table_height_m, "table_height_m");
  if (!(table_top_side_m >= workspace_size_m))
    err << "table_top_side_m must be >= workspace_size_m; ";
  nonNegative(object_count_lambda, "object_count_lambda");
  positive(drop_height_m, "drop_height_m");
  nonNegative(drop_clearance_m, "drop_clearance_m");
  positive(drop_settle_s, "drop_settle_s");
  if (!(bin_margin_m >= 0.0 && 2.0 * bin_margin_m < workspace_size_m))
    err << "bin_margin_m must be in [0, workspace_size_m / 2); ";
  positive(bin_wall_height_m, "bin_wall_height_m");
  positive(bin_wall_thickness_m, "bin_wall_thickness_m");
  if (!(packed_xy_min_m >= 0.0 && packed_xy_min_m <= packed_xy_max_m &&
        packed_xy_max_m <= workspace_size_m))
    err << "packed_xy_min_m, packed_xy_max_m must satisfy 0 <= min <= max <= workspace_size_m; ";
  nonNegative(packed_gap_m, "packed_gap_m");
  atLeast(packed_max_attempts, 1, "packed_max_attempts");
  if (const std::string e = settle.validate(); !e.empty()) err << "settle: " << e;
  atLeast(max_settle_rounds, 1, "max_settle_rounds");
  atLeast(max_views, 1, "max_views");
  if (!(view_radius_min_factor > 0.0 && view_radius_min_factor <= view_radius_max_factor))
    err << "view_radius_min_factor must be in (0, view_radius_max_factor]; ";
  if (!(view_min_polar_rad > 0.0 && view_min_polar_rad <= view_max_polar_rad &&
        view_max_polar_rad < 1.5))
    err << "view polar angles must satisfy 0 < min <= max < 1.5 rad; ";
  if (const std::string e = robot_views.validate(); !e.empty()) err << "robot_views: " << e;
  if (const std::string e = camera.validate(); !e.empty()) err << "camera: " << e;
  atLeast(max_scene_attempts, 1, "max_scene_attempts");
  atLeast(grasps_per_scene, 0, "grasps_per_scene");
  atLeast(yaws_per_point, 1, "yaws_per_point");
  nonNegative(depth_eps, "depth_eps");
  if (!(min_normal_z > -1.0 && min_normal_z < 1.0)) err << "min_normal_z must be in (-1, 1); ";
  if (!(crop_margin_m >= 0.0 && 2.0 * crop_margin_m < workspace_size_m))
    err << "crop_margin_m must be in [0, workspace_size_m / 2); ";
  nonNegative(crop_above_plane_m, "crop_above_plane_m");
  atLeast(max_point_draws, 1, "max_point_draws");
  if (const std::string e = gripper.validate(); !e.empty()) err << "gripper: " << e;
  if (const std::string e = judge.validate(); !e.empty()) err << "judge: " << e;
  return err.str();
}

}  // namespace apm::experiments
