#include "apm/experiments/vgn_data_config_json.hpp"

#include "apm/io/config_json.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/sim/grasp_judge_json.hpp"

namespace apm::experiments {
namespace {

nlohmann::json settleJson(const sim::SettleConfig& c) {
  return {{"static_friction", c.static_friction},   {"collision_margin_m", c.collision_margin_m},
          {"tube_wall_segments", c.tube_wall_segments}, {"time_step_s", c.time_step_s},
          {"solver_iterations", c.solver_iterations}, {"gravity_mps2", c.gravity_mps2},
          {"check_interval_s", c.check_interval_s}, {"rest_speed_mps", c.rest_speed_mps},
          {"timeout_s", c.timeout_s}};
}

nlohmann::json robotViewsJson(const VgnRobotViewConfig& c) {
  return {{"camera_height_min_m", c.camera_height_min_m},
          {"camera_height_max_m", c.camera_height_max_m},
          {"distance_min_m", c.distance_min_m},
          {"distance_max_m", c.distance_max_m},
          {"azimuth_spread_max_rad", c.azimuth_spread_max_rad},
          {"look_at_jitter_m", c.look_at_jitter_m},
          {"look_at_height_max_m", c.look_at_height_max_m}};
}

}  // namespace

nlohmann::json toJson(const VgnDataConfig& c) {
  return {{"workspace_size_m", c.workspace_size_m},
          {"grid_resolution", c.grid_resolution},
          {"cloud_resolution", c.cloud_resolution},
          {"plane_height_m", c.plane_height_m},
          {"table_height_m", c.table_height_m},
          {"table_top_side_m", c.table_top_side_m},
          {"object_count_lambda", c.object_count_lambda},
          {"object_ids", c.object_ids},
          {"drop_height_m", c.drop_height_m},
          {"drop_clearance_m", c.drop_clearance_m},
          {"drop_settle_s", c.drop_settle_s},
          {"bin_margin_m", c.bin_margin_m},
          {"bin_wall_height_m", c.bin_wall_height_m},
          {"bin_wall_thickness_m", c.bin_wall_thickness_m},
          {"packed_xy_min_m", c.packed_xy_min_m},
          {"packed_xy_max_m", c.packed_xy_max_m},
          {"packed_gap_m", c.packed_gap_m},
          {"packed_max_attempts", c.packed_max_attempts},
          {"settle", settleJson(c.settle)},
          {"max_settle_rounds", c.max_settle_rounds},
          {"view_mode", vgnViewModeName(c.view_mode)},
          {"robot_views", robotViewsJson(c.robot_views)},
          {"max_views", c.max_views},
          {"view_radius_min_factor", c.view_radius_min_factor},
          {"view_radius_max_factor", c.view_radius_max_factor},
          {"view_max_polar_rad", c.view_max_polar_rad},
          {"view_min_polar_rad", c.view_min_polar_rad},
          {"camera", io::toJson(c.camera)},
          {"max_scene_attempts", c.max_scene_attempts},
          {"grasps_per_scene", c.grasps_per_scene},
          {"yaws_per_point", c.yaws_per_point},
          {"depth_eps", c.depth_eps},
          {"min_normal_z", c.min_normal_z},
          {"crop_margin_m", c.crop_margin_m},
          {"crop_above_plane_m", c.crop_above_plane_m},
          {"max_point_draws", c.max_point_draws},
          {"gripper", io::toJson(c.gripper)},
          {"judge", sim::toJson(c.judge)}};
}

}  // namespace apm::experiments
