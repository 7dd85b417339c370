#pragma once
// What VGN's data generator draws from, as numbers (Breyer et al. 2020, scripts/generate_data.py
// and vgn/simulation.py in ethz-asl/vgn), with the places where our simulator differs. The
// protocol itself is written out in vgn_scene_data.hpp; docs/vgn_data.md has the whole story.
//
// Frames: the workspace W' is a cube of workspace_size_m whose corner is its origin, axes as the
// world's (a pure translation); the table top lies at z = plane_height_m in it, as VGN's plane
// does. The TSDF grid covers exactly this cube.
#include <string>
#include <vector>

#include "apm/core/camera.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/experiments/vgn_robot_views.hpp"
#include "apm/sim/grasp_judge.hpp"
#include "apm/sim/scene_settle.hpp"

namespace apm::experiments {

enum class VgnSceneKind { Pile, Packed };
// "pile", "packed".
[[nodiscard]] const char* vgnSceneKindName(VgnSceneKind kind);
// Throws std::invalid_argument for another name.
[[nodiscard]] VgnSceneKind vgnSceneKindFromName(const std::string& name);

struct VgnDataConfig {
  // Workspace and grids.
  double workspace_size_m = 0.3;    // VGN: 6 * finger depth
  int grid_resolution = 40;         // the network's input grid
  int cloud_resolution = 120;       // VGN samples grasp points on a 120^3 TSDF's surface
  double plane_height_m = 0.05;     // table top in the workspace frame (VGN: finger depth)
  double table_height_m = 0.50;     // world height of the top (only moves the world frame)
  double table_top_side_m = 0.60;   // square top (VGN: plane.urdf at scale 0.6; size estimated)

  // Objects: count = Poisson(object_count_lambda) + 1, models drawn uniformly with replacement.
  double object_count_lambda = 4.0;       // VGN: OBJECT_COUNT_LAMBDA
  std::vector<std::string> object_ids;    // empty: every model of the catalogue

  // Pile: objects dropped one by one with a uniformly random orientation, their bounds centred
  // at x, y uniform in [1/3, 2/3] of the workspace and drop_height_m above the top, inside a bin
  // (VGN's box.urdf at scale 1.3; its walls are our estimate: inner side = the workspace less
  // bin_margin_m per side, bin_wall_height_m high); each drop settles for drop_settle_s, then the
  // bin goes and the pile settles.
  double drop_height_m = 0.2;             // VGN: table height + 0.2
  double drop_clearance_m = 0.005;        // a drop starts at least this far above what is there
  double drop_settle_s = 1.0;             // VGN: wait_for_objects_to_rest(timeout=1.0)
  double bin_margin_m = 0.02;
  double bin_wall_height_m = 0.2;
  double bin_wall_thickness_m = 0.01;

  // Packed: upright objects at a random yaw, their frame origin at x, y uniform in
  // [packed_xy_min_m, packed_xy_max_m], packed_gap_m above the top, kept only if they touch
  // nothing; at most packed_max_attempts draws per scene (VGN: 12).
  double packed_xy_min_m = 0.08;
  double packed_xy_max_m = 0.22;
  double packed_gap_m = 0.002;
  int packed_max_attempts = 12;

  // After placing: settle, drop objects whose origin left the workspace cube, repeat
  // (VGN: remove_and_wait).
  sim::SettleConfig settle;
  int max_settle_rounds = 10;

  // Views: n uniform in [1, max_views], each on a sphere around the workspace's bottom centre:
  // radius uniform in [min, max] * workspace size, polar angle uniform in [0, max_polar_rad],
  // azimuth uniform in [0, 2 pi), looking at the centre. VGN's camera: 640x480, f = 540.
  // view_mode Robot draws the views as vgn_robot_views.hpp says instead (the radius and polar
  // fields are then unused); useRobotViews() sets it with the episodes' camera and view budget.
  VgnViewMode view_mode = VgnViewMode::Vgn;
  VgnRobotViewConfig robot_views;
  int max_views = 6;                       // VGN: MAX_VIEWPOINT_COUNT
  double view_radius_min_factor = 1.6;
  double view_radius_max_factor = 2.4;
  double view_max_polar_rad = 0.7853981633974483;  // pi / 4
  double view_min_polar_rad = 1e-3;        // ours: a straight-down view has no defined roll
  core::CameraConfig camera{{640, 480, 540.0, 540.0, 320.0, 240.0}, 0.1, 2.0};
  int max_scene_attempts = 10;             // redraws when the cropped cloud is empty

  // Grasps: a point of the cropped cloud (crop_margin_m inside the workspace's sides, from
  // crop_above_plane_m above the top) whose normal has z > min_normal_z, an offset d uniform in
  // [-depth_eps, 1 + depth_eps] * finger depth along the normal, tried at yaws_per_point yaws
  // uniform in [0, pi] about the approach (-normal).
  int grasps_per_scene = 120;              // VGN: GRASPS_PER_SCENE
  int yaws_per_point = 6;                  // VGN: num_rotations
  double depth_eps = 0.1;                  // VGN: eps
  double min_normal_z = -0.1;
  double crop_margin_m = 0.02;
  double crop_above_plane_m = 0.005;
  int max_point_draws = 1000;              // ours: VGN redraws without a bound

  // The judge of each trial (the physical criterion) and its gripper.
  core::GripperModel gripper;
  sim::GraspJudgeConfig judge;

  // Views as the TIAGo head camera takes them in an episode: view_mode Robot, the episodes'
  // camera (core::CameraConfig's defaults: 320x240, f = 230.5, 0.05-5 m) and 1-30 views (the
  // simple and complex cells' budget).
  void useRobotViews();

  [[nodiscard]] double gridVoxel_m() const { return workspace_size_m / grid_resolution; }
  // Empty when usable, otherwise the offending fields.
  [[nodiscard]] std::string validate() const;
};

}  // namespace apm::experiments
