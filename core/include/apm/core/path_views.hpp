#pragma once
// Camera poses along a candidate path (paper II-A: each path holds base poses and SE(3) camera
// poses): at positions sampled along the path the base faces the target, the head camera sits at
// a fixed offset from the base centre, at each camera height the torso allows, and looks at the
// target with a level horizon (lookAtCameraPose). Each view carries its distance along the path
// from the robot: eq. (2)'s dist, which ig_distance_m clamps at min_ig_distance_m.
//
// Positions: the path cells picked by `sampling`, the start cell only if include_start, and
// always the goal cell. Heights: one view per entry of camera_heights_m at every position (the
// reference evaluates 1.08 m and 1.42 m and keeps the better per azimuth; views of one position
// share position_index so the IG consumer can do the same; a single entry keeps one height).
// A position whose camera would stand less than min_target_distance_m in front of the target
// (horizontally, along the base's heading) gets no views.
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/grid_path.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

enum class ViewSampling : std::uint8_t {
  EveryKCells,       // cells k, 2k, ... after the start
  EveryDistance,     // the first cell at or past each multiple of every_distance_m along the path
  EveryAzimuthStep,  // a cell whose azimuth around the target has turned azimuth_step_rad since
                     // the last view (the reference sums the gains of the azimuths a path sweeps)
};

struct PathViewConfig {
  ViewSampling sampling = ViewSampling::EveryDistance;
  int every_k_cells = 5;             // reference waypoint spacing
  double every_distance_m = 0.4;     // about 5 straight cells of 0.08 m
  double azimuth_step_rad = 20.0 * std::numbers::pi / 180.0;  // the goals' spacing
  bool include_start = false;  // the robot's own view was just integrated
  // Reference candidates (TIAGo++ torso: optical frame 1.0665 m to 1.4165 m above the floor).
  std::vector<double> camera_heights_m{1.08, 1.42};
  // Optical frame in base_footprint, head straight: 0.2158 m ahead (TIAGo++ URDF; 0.022 m to the
  // left there, 0 by default since the head pans to centre the target).
  double camera_forward_m = 0.2158;
  double camera_left_m = 0.0;
  double min_ig_distance_m = 0.3;     // eq. (2): dist clamped at 0.3 m
  double min_target_distance_m = 0.05;

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const PathViewConfig&) const = default;
};

struct PathView {
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();  // optical frame, looking at target
  Pose2 base_W;               // base at the path cell's centre, facing the target
  int path_index = 0;         // index into the path's cells
  int position_index = 0;     // sampled position (shared by the views at different heights)
  int height_index = 0;       // index into camera_heights_m
  double path_distance_m = 0.0;  // along the path from its start cell to path_index
  double ig_distance_m = 0.0;    // max(path_distance_m, min_ig_distance_m)
};

// The path cell indices that get views (increasing; the goal's is last). Empty for an empty path.
[[nodiscard]] std::vector<int> sampleViewPositions(const GridPath& path,
                                                   const Eigen::Vector3d& target_W,
                                                   const PathViewConfig& config);

// Views along the path, ordered by position, then height. Throws std::invalid_argument if
// config.validate() fails. The overload with `out` reuses its storage.
[[nodiscard]] std::vector<PathView> viewsAlongPath(const GridPath& path,
                                                   const Eigen::Vector3d& target_W,
                                                   const PathViewConfig& config = PathViewConfig{});
void viewsAlongPath(const GridPath& path, const Eigen::Vector3d& target_W,
                    const PathViewConfig& config, std::vector<PathView>& out);

}  // namespace apm::core
