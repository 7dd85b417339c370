#pragma once
// The main job of the foundation: generate a scene, take head-camera views along a short arc
// around the rough target, integrate the target TSDF and the navigation map, and export
// everything (scene JSON, depth PNGs, TSDF .npy + mesh PLY, occupancy PNG, a summary JSON).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/core/camera.hpp"
#include "apm/core/navigation_map.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/core/pose2.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::app {

struct MappingDemoConfig {
  sim::SceneGenConfig scene;  // kind, seed, layout
  core::CameraConfig camera;  // the reference head camera, 320x240
  core::TsdfVolume::Config tsdf;
  core::NavigationMap::Config navigation;  // centred on the rough target at run time
  sim::DepthNoiseConfig noise;             // off by default
  int view_count = 6;
  double arc_span_rad = 1.0471975511965976;  // 60 deg around the target, starting at the start pose
  double torso_m = 0.2;                      // camera about 1.27 m above the floor
  double base_clearance_m = 0.15;            // beyond the 0.27 m footprint, from obstacles
  int occupancy_png_scale = 4;               // pixels per cell in navmap.png

  MappingDemoConfig() { scene.kind = sim::SceneKind::Complex; scene.seed = 1; }
  [[nodiscard]] std::string validate() const;
};

// JSON form: {"scene": {"kind", "seed"}, "camera": {...}, "tsdf": {...}, "navigation": {...},
// "noise": {...}, "view_count", "arc_span_rad", "torso_m", "base_clearance_m",
// "occupancy_png_scale"}; missing fields keep their defaults; errors name the field.
MappingDemoConfig mappingDemoConfigFromJson(const nlohmann::json& j);
nlohmann::json toJson(const MappingDemoConfig& config);

struct ViewRecord {
  core::Pose2 base;  // T_W_B
  double torso_m = 0, pan_rad = 0, tilt_rad = 0;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  std::size_t valid_pixels = 0;
  double render_ms = 0, tsdf_ms = 0, navigation_ms = 0;
};

struct MappingDemoResult {
  sim::Scene scene;
  std::vector<ViewRecord> views;
  std::size_t tsdf_observed_voxels = 0;
  std::size_t tsdf_voxels = 0;
  std::size_t surface_vertices = 0, surface_triangles = 0, surface_points = 0;
  // Surface points of the TSDF: mean and 95th-percentile distance to the true scene geometry.
  double surface_error_mean_m = 0, surface_error_p95_m = 0;
  std::size_t cells_free = 0, cells_occupied = 0, cells_unknown = 0;
  // Navigation map against the simulator's truth (obstacle and table footprints):
  // recall = truly blocked cells that the map calls Occupied / truly blocked cells it observed;
  // false_occupied = Occupied cells farther than one cell from any true footprint.
  double obstacle_recall = 0;
  std::size_t false_occupied_cells = 0;
  std::vector<std::string> files;  // written, relative to the output folder
};

// Runs the job and writes into out_dir (created). Throws std::invalid_argument for a bad config,
// std::runtime_error if the scene or a view cannot be made or a file cannot be written.
MappingDemoResult runMappingDemo(const MappingDemoConfig& config,
                                 const std::filesystem::path& out_dir);

// Human-readable summary (what the CLI prints) and its JSON form (summary.json).
std::string formatSummary(const MappingDemoResult& result, const std::filesystem::path& out_dir);
nlohmann::json summaryJson(const MappingDemoResult& result);

}  // namespace apm::app
