#pragma once
// The TIAGo head camera's views of a workspace, drawn as an episode takes them, so that a network
// trained on them sees what the planner's grid sees: the head camera 1.08-1.42 m above the floor
// (path_views.hpp's camera_heights_m, torso down and up), from the start 2.0 m away down to the
// 0.75 m grasp ring, pointed at the target, all views of one episode from one side of the table.
// Elevations come out at about 14-57 degrees above horizontal, slant distances 0.8-2.3 m (VGN's
// own views: 45-90 degrees, 0.48-0.72 m).
//
// Per scene: a bearing phi0 uniform in [0, 2 pi) and a sector half-width s uniform in
// [0, azimuth_spread_max_rad]. Per view: bearing phi0 + s * U(-1, 1), horizontal distance from the
// workspace's centre uniform in [distance_min_m, distance_max_m], camera height uniform in
// [camera_height_min_m, camera_height_max_m], looking at a point within look_at_jitter_m of the
// centre (each horizontal axis) and up to look_at_height_max_m above the table top.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/random.hpp"

namespace apm::experiments {

enum class VgnViewMode { Vgn, Robot };
// "vgn", "robot"; the reverse throws std::invalid_argument naming the value.
[[nodiscard]] const char* vgnViewModeName(VgnViewMode mode);
[[nodiscard]] VgnViewMode vgnViewModeFromName(const std::string& name);

struct VgnRobotViewConfig {
  double camera_height_min_m = 1.08;   // world height of the head camera, torso down
  double camera_height_max_m = 1.42;   // torso up
  double distance_min_m = 0.6;         // the 0.75 m ring less the camera's offset ahead of the base
  double distance_max_m = 2.1;         // the start: table 2.0 m away, the target up to 0.1 m past it
  double azimuth_spread_max_rad = 1.5707963267948966;  // pi / 2: one side of the table
  double look_at_jitter_m = 0.04;      // the head points at the target's box, not the centre
  double look_at_height_max_m = 0.12;  // above the table top

  [[nodiscard]] std::string validate() const;  // empty when usable, else the fields at fault
};

// `count` views of the workspace whose table top centre is table_centre_W (world z = the top).
[[nodiscard]] std::vector<Eigen::Isometry3d> drawRobotViews(const VgnRobotViewConfig& config,
                                                            const Eigen::Vector3d& table_centre_W,
                                                            std::int64_t count, core::Rng& rng);

}  // namespace apm::experiments
