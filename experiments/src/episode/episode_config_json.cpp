#include "episode_config_json.hpp"

#include "apm/io/planner_config_json.hpp"

namespace apm::experiments {

nlohmann::json toJson(const robot::IkConfig& c) {
  return {{"position_tolerance_m", c.position_tolerance_m},
          {"orientation_tolerance_rad", c.orientation_tolerance_rad},
          {"max_iterations", c.max_iterations},
          {"max_attempts", c.max_attempts},
          {"initial_damping", c.initial_damping},
          {"orientation_weight_m", c.orientation_weight_m},
          {"max_step_rad", c.max_step_rad}};
}

nlohmann::json toJson(const robot::ArmPlannerConfig& c) {
  return {{"time_budget_s", c.time_budget_s},
          {"pre_grasp_offset_m", c.pre_grasp_offset_m},
          {"grasp_ik_candidates", c.grasp_ik_candidates},
          {"edge_resolution_rad", c.edge_resolution_rad},
          {"shortcut_attempts", c.shortcut_attempts},
          {"ik", toJson(c.ik)}};
}

nlohmann::json toJson(const robot::ArmCollisionConfig& c) {
  return {{"arm_link_radius_m", c.arm_link_radius_m},
          {"wrist_length_m", c.wrist_length_m},
          {"padding_m", c.padding_m},
          {"include_gripper_shapes", c.include_gripper_shapes},
          {"body_links", c.body_links},
          {"allowed_pair_samples", c.allowed_pair_samples},
          {"always_colliding_fraction", c.always_colliding_fraction},
          {"seed", c.seed}};
}

nlohmann::json toJson(const robot::CameraVelocityControllerConfig& c) {
  return {{"max_base_linear_mps", c.max_base_linear_mps},
          {"max_base_angular_radps", c.max_base_angular_radps},
          {"max_torso_mps", c.max_torso_mps},
          {"max_head_radps", c.max_head_radps},
          {"position_gain_per_s", c.position_gain_per_s},
          {"orientation_gain_per_s", c.orientation_gain_per_s},
          {"orientation_weight_m", c.orientation_weight_m},
          {"damping", c.damping},
          {"pan_centering_gain_per_s", c.pan_centering_gain_per_s}};
}

nlohmann::json toJson(const RobotMotionConfig& c) {
  return {{"torso_m", c.torso_m},
          {"control_dt_s", c.control_dt_s},
          {"max_step_time_s", c.max_step_time_s},
          {"arrived_position_m", c.arrived_position_m},
          {"arrived_angle_rad", c.arrived_angle_rad},
          {"controller", toJson(c.controller)}};
}

nlohmann::json toJson(const GraspExecutionConfig& c) {
  return {{"arm_candidates", toString(c.arm_candidates)},
          {"arm_planner", toJson(c.arm_planner)},
          {"torso_ik", toJson(c.torso_ik)},
          {"arm_collision", toJson(c.arm_collision)},
          {"judge", toJson(c.judge)},
          {"gripper", io::toJson(c.gripper)},
          {"base_yaw_count", c.base_yaw_count},
          {"max_candidates", c.max_candidates},
          {"reference_torso_m", c.reference_torso_m},
          {"reference_ik", toJson(c.reference_ik)}};
}

nlohmann::json toJson(const sim::DepthNoiseConfig& c) {
  return {{"enabled", c.enabled},
          {"axial_base_m", c.axial_base_m},
          {"axial_quadratic_per_m", c.axial_quadratic_per_m},
          {"axial_offset_m", c.axial_offset_m},
          {"dropout_probability", c.dropout_probability}};
}

// Kind and seed are the spec's; every other field shapes the scene.
nlohmann::json toJson(const sim::SceneGenConfig& c) {
  return {{"table_distance_m", c.table_distance_m},
          {"table_height_min_m", c.table_height_min_m},
          {"table_height_max_m", c.table_height_max_m},
          {"table_top_size_m", {c.table_top_size_m.x(), c.table_top_size_m.y()}},
          {"table_thickness_m", c.table_thickness_m},
          {"table_leg_size_m", c.table_leg_size_m},
          {"floor_size_m", c.floor_size_m},
          {"simple_square_m", c.simple_square_m},
          {"complex_square_m", c.complex_square_m},
          {"simple_object_ids", c.simple_object_ids},
          {"complex_object_ids", c.complex_object_ids},
          {"lying_probability", c.lying_probability},
          {"object_spacing", objectSpacingName(c.object_spacing)},
          {"rest_gap_m", c.rest_gap_m},
          {"table_edge_margin_m", c.table_edge_margin_m},
          {"max_object_attempts", c.max_object_attempts},
          {"max_scene_attempts", c.max_scene_attempts},
          {"target_excluded_last_n", c.target_excluded_last_n},
          {"obstacle_side_min_m", c.obstacle_side_min_m},
          {"obstacle_side_max_m", c.obstacle_side_max_m},
          {"obstacle_height_min_m", c.obstacle_height_min_m},
          {"obstacle_height_max_m", c.obstacle_height_max_m},
          {"obstacle_max_bearing_offset_rad", c.obstacle_max_bearing_offset_rad},
          {"robot_footprint_radius_m", c.robot_footprint_radius_m},
          {"obstacle_robot_clearance_m", c.obstacle_robot_clearance_m},
          {"obstacle_table_clearance_m", c.obstacle_table_clearance_m},
          {"table_approach_offset_m", c.table_approach_offset_m},
          {"min_free_table_sides", c.min_free_table_sides},
          {"max_obstacle_attempts", c.max_obstacle_attempts},
          {"hard_far_band_m", c.hard_far_band_m},
          {"hard_lateral_fraction", c.hard_lateral_fraction},
          {"hard_occluder_jitter_m", c.hard_occluder_jitter_m},
          {"hard_occluder_min_gap_m", c.hard_occluder_min_gap_m},
          {"hard_occluder_max_gap_m", c.hard_occluder_max_gap_m},
          {"rough_target_margin_xy_m", c.rough_target_margin_xy_m},
          {"rough_target_margin_top_m", c.rough_target_margin_top_m},
          {"rough_target_offset_m", c.rough_target_offset_m}};
}

nlohmann::json toJson(const EpisodeRunnerConfig& c) {
  return {{"start_distance_m", c.start_distance_m},
          {"back_off_m", c.back_off_m},
          {"arm_plan_budget_s", c.arm_plan_budget_s},
          {"scene", toJson(c.scene)},
          {"depth_noise", toJson(c.depth_noise)}};
}

}  // namespace apm::experiments
