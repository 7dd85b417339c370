#include "apm/io/planner_config_json.hpp"

#include <array>
#include <utility>

#include "apm/io/config_json.hpp"  // toJson of TsdfVolume::Config and NavigationMap::Config
#include "apm/io/json_field_reader.hpp"
#include "apm/io/vgn_detector_config_json.hpp"  // defined here, with the readers it shares

namespace apm::io {

using nlohmann::json;

namespace {

constexpr std::array<EnumName<core::PixelStepRule>, 2> kPixelStepRules{{
    {core::PixelStepRule::FixedRange, "fixed_range"},
    {core::PixelStepRule::PerView, "per_view"},
}};
constexpr std::array<EnumName<core::GridHeuristic>, 2> kHeuristics{{
    {core::GridHeuristic::Euclidean, "euclidean"},
    {core::GridHeuristic::Octile, "octile"},
}};
constexpr std::array<EnumName<core::ViewSampling>, 3> kViewSamplings{{
    {core::ViewSampling::EveryKCells, "every_k_cells"},
    {core::ViewSampling::EveryDistance, "every_distance"},
    {core::ViewSampling::EveryAzimuthStep, "every_azimuth_step"},
}};
constexpr std::array<EnumName<core::GraspStabilityConfig::Rule>, 2> kStabilityRules{{
    {core::GraspStabilityConfig::Rule::kEveryStep, "every_step"},
    {core::GraspStabilityConfig::Rule::kWindowMean, "window_mean"},
}};
// core::toString(GraspFilterPoints)'s names.
constexpr std::array<EnumName<core::GraspFilterPoints>, 2> kGraspFilterPoints{{
    {core::GraspFilterPoints::Reference, "reference"},
    {core::GraspFilterPoints::ContactCentre, "contact_centre"},
}};

constexpr std::array<EnumName<core::GraspChoice>, 2> kGraspChoices{{
    {core::GraspChoice::BestReach, "best_reach"},
    {core::GraspChoice::BestQualityReachable, "best_quality_reachable"},
}};

json vec3Json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Reads one object into c (in place: fields left out keep c's values), rejects unknown fields,
// then validates; a nested struct is read the same way under "<context>.<member>", so its errors
// carry the full path and are reported before its parent's.
template <class T>
void readObject(const json& j, T& c, const std::string& context);

template <class T>
void nested(FieldReader& r, const std::string& key, T& member) {
  if (const json* v = r.find(key)) readObject(*v, member, r.context() + "." + key);
}

void read(FieldReader& r, core::TsdfVolumeConfig& c) {
  r.number("size_m", c.size_m);
  r.integer("resolution", c.resolution);
  r.number("truncation_m", c.truncation_m);
  r.integer("num_threads", c.num_threads);
}

void read(FieldReader& r, core::NavigationMapConfig& c) {
  r.number("size_m", c.size_m);
  r.number("cell_m", c.cell_m);
  r.vec2("centre_W", c.centre_W);
  r.number("min_z_m", c.min_z_m);
  r.number("max_z_m", c.max_z_m);
  r.number("voxel_z_m", c.voxel_z_m);
  r.number("floor_max_z_m", c.floor_max_z_m);
  r.number("min_obstacle_z_m", c.min_obstacle_z_m);
  r.number("max_obstacle_z_m", c.max_obstacle_z_m);
  r.number("max_range_m", c.max_range_m);
  r.integer("pixel_stride", c.pixel_stride);
  r.number("surface_fill_max_gap_m", c.surface_fill_max_gap_m);
  r.number("log_odds_hit", c.log_odds_hit);
  r.number("log_odds_miss", c.log_odds_miss);
  r.number("log_odds_min", c.log_odds_min);
  r.number("log_odds_max", c.log_odds_max);
  r.number("occupied_log_odds", c.occupied_log_odds);
  r.number("free_log_odds", c.free_log_odds);
}

void read(FieldReader& r, core::InformationGainConfig& c) {
  r.number("pixel_step_px", c.pixel_step_px);
  r.number("pixel_step_range_m", c.pixel_step_range_m);
  r.enumeration("pixel_step_rule", c.pixel_step_rule, kPixelStepRules);
  r.number("ray_start_before_box_m", c.ray_start_before_box_m);
  r.number("ray_end_after_box_m", c.ray_end_after_box_m);
  r.number("march_step_voxels", c.march_step_voxels);
  r.vec3("box_margin_m", c.box_margin_m);
  r.number("observed_band_limit", c.observed_band_limit);
  r.integer("num_threads", c.num_threads);
}

void read(FieldReader& r, core::GridAStarConfig& c) {
  r.number("inflation_radius_m", c.inflation_radius_m);
  r.boolean("treat_unknown_as_free", c.treat_unknown_as_free);
  r.enumeration("heuristic", c.heuristic, kHeuristics);
  r.integer("max_expansions_per_goal", c.max_expansions_per_goal);
  r.number("max_time_per_goal_s", c.max_time_per_goal_s);
  r.integer("min_solved_goals", c.min_solved_goals);
  r.number("budget_retry_factor", c.budget_retry_factor);
  r.boolean("multi_goal", c.multi_goal);
  r.number("start_recovery_radius_m", c.start_recovery_radius_m);
}

void read(FieldReader& r, core::MomentumConfig& c) {
  r.number("grasp_mode_momentum", c.grasp_mode_momentum);
  r.number("explore_momentum", c.explore_momentum);
  r.number("deadlock_azimuth_rad", c.deadlock_azimuth_rad);
  r.number("deadlock_min_progress_m", c.deadlock_min_progress_m);
}

void read(FieldReader& r, core::GraspStabilityConfig& c) {
  r.integer("window_steps", c.window_steps);
  r.number("quality_threshold", c.quality_threshold);
  r.integer("match_radius_vox", c.match_radius_vox);
  r.enumeration("rule", c.rule, kStabilityRules);
}

void read(FieldReader& r, core::SupportPlaneConfig& c) {
  r.number("search_below_m", c.search_below_m);
  r.number("search_above_m", c.search_above_m);
  r.number("height_bin_m", c.height_bin_m);
  r.number("plane_tolerance_m", c.plane_tolerance_m);
  r.number("cell_m", c.cell_m);
  r.number("grid_half_size_m", c.grid_half_size_m);
  r.integer("min_cell_points", c.min_cell_points);
  r.integer("min_plane_points", c.min_plane_points);
  r.integer("pixel_stride", c.pixel_stride);
}

void read(FieldReader& r, core::PerceptionConfig& c) {
  nested(r, "tsdf", c.tsdf);
  nested(r, "navigation", c.navigation);
  nested(r, "stability", c.stability);
  nested(r, "support_plane", c.support_plane);
  r.number("base_free_radius_m", c.base_free_radius_m);
  r.number("top_grasp_max_angle_rad", c.top_grasp_max_angle_rad);
}

void read(FieldReader& r, core::PathUtilityConfig& c) {
  r.enumeration("grasp_choice", c.grasp_choice, kGraspChoices);
  r.boolean("distance_weighting", c.distance_weighting);
  r.number("min_distance_m", c.min_distance_m);
  r.number("min_exec_length_m", c.min_exec_length_m);
  r.boolean("best_height_per_position", c.best_height_per_position);
  r.integer("reach_yaw_count", c.reach_yaw_count);
  r.number("reach_yaw_span_rad", c.reach_yaw_span_rad);
}

void read(FieldReader& r, core::GripperModel& c) {
  r.number("max_opening_m", c.max_opening_m);
  r.number("finger_depth_m", c.finger_depth_m);
  r.number("fingertip_past_centre_m", c.fingertip_past_centre_m);
  r.number("finger_thickness_m", c.finger_thickness_m);
  r.number("finger_width_m", c.finger_width_m);
  r.number("palm_depth_m", c.palm_depth_m);
  r.number("palm_width_m", c.palm_width_m);
  r.number("min_finger_clearance_m", c.min_finger_clearance_m);
}

void read(FieldReader& r, core::TargetSegmentationConfig& c) {
  r.integer("min_component_voxels", c.min_component_voxels);
}

void read(FieldReader& r, core::AntipodalGraspDetectorConfig& c) {
  nested(r, "gripper", c.gripper);
  r.number("friction_coefficient", c.friction_coefficient);
  r.number("min_width_m", c.min_width_m);
  r.integer("approach_count", c.approach_count);
  r.number("support_spacing_vox", c.support_spacing_vox);
  r.number("unobserved_surface_credit", c.unobserved_surface_credit);
  r.number("body_sample_spacing_vox", c.body_sample_spacing_vox);
  r.integer("approach_sectors", c.approach_sectors);
  r.integer("label_radius_vox", c.label_radius_vox);
  r.number("smoothing_sigma_vox", c.smoothing_sigma_vox);
  r.number("mask_distance_m", c.mask_distance_m);
  r.number("quality_threshold", c.quality_threshold);
  r.integer("nms_size_vox", c.nms_size_vox);
  r.number("min_height_above_origin_m", c.min_height_above_origin_m);
  r.number("max_approach_up_z", c.max_approach_up_z);
  r.boolean("reject_top_grasps", c.reject_top_grasps);
  r.number("top_grasp_min_down_z", c.top_grasp_min_down_z);
  r.enumeration("filter_points", c.filter_points, kGraspFilterPoints);
  r.boolean("table_check", c.table_check);
  r.number("table_clearance_m", c.table_clearance_m);
  r.integer("surface_stride", c.surface_stride);
  r.boolean("target_contacts_only", c.target_contacts_only);
  nested(r, "target_segmentation", c.target_segmentation);
}

void read(FieldReader& r, core::BaseGoalConfig& c) {
  r.integer("num_goals", c.num_goals);
  r.number("explore_radius_m", c.explore_radius_m);
  r.number("grasp_radius_m", c.grasp_radius_m);
  r.number("first_azimuth_rad", c.first_azimuth_rad);
  r.number("footprint_radius_m", c.footprint_radius_m);
  r.boolean("treat_unknown_as_free", c.treat_unknown_as_free);
  r.boolean("require_free_diagonal_neighbour", c.require_free_diagonal_neighbour);
}

void read(FieldReader& r, core::BaseMotionConfig& c) {
  r.number("max_step_m", c.max_step_m);
  r.integer("lookahead_cells", c.lookahead_cells);
}

void read(FieldReader& r, core::PathViewConfig& c) {
  r.enumeration("sampling", c.sampling, kViewSamplings);
  r.integer("every_k_cells", c.every_k_cells);
  r.number("every_distance_m", c.every_distance_m);
  r.number("azimuth_step_rad", c.azimuth_step_rad);
  r.boolean("include_start", c.include_start);
  r.numbers("camera_heights_m", c.camera_heights_m);
  r.number("camera_forward_m", c.camera_forward_m);
  r.number("camera_left_m", c.camera_left_m);
  r.number("min_ig_distance_m", c.min_ig_distance_m);
  r.number("min_target_distance_m", c.min_target_distance_m);
}

void read(FieldReader& r, core::ExecCheckConfig& c) {
  r.boolean("enabled", c.enabled);
  r.integer("max_checks_per_goal", c.max_checks_per_goal);
}

void read(FieldReader& r, core::ObservedWorldConfig& c) {
  r.number("table_thickness_m", c.table_thickness_m);
  r.number("obstacle_radius_m", c.obstacle_radius_m);
}

void read(FieldReader& r, core::ActPerMoMaConfig& c) {
  nested(r, "perception", c.perception);
  nested(r, "goals", c.goals);
  nested(r, "astar", c.astar);
  nested(r, "views", c.views);
  nested(r, "ig", c.ig);
  nested(r, "utility", c.utility);
  nested(r, "momentum", c.momentum);
  nested(r, "motion", c.motion);
  nested(r, "exec_check", c.exec_check);
  nested(r, "observed_world", c.observed_world);
  r.number("ig_weight", c.ig_weight);
  r.number("exec_weight", c.exec_weight);
  r.number("grasp_mode_min_coverage_rad", c.grasp_mode_min_coverage_rad);
  r.number("exec_threshold", c.exec_threshold);
  r.number("arm_activation_radius_m", c.arm_activation_radius_m);
  r.integer("max_views", c.max_views);
  r.boolean("ig_only", c.ig_only);
  r.number("ig_only_grasp_radius_m", c.ig_only_grasp_radius_m);
  r.boolean("no_weights", c.no_weights);
  r.boolean("activate_on_any_reach", c.activate_on_any_reach);
}

void read(FieldReader& r, core::BreyerPolicyConfig& c) {
  nested(r, "perception", c.perception);
  nested(r, "goals", c.goals);
  nested(r, "astar", c.astar);
  nested(r, "ig", c.ig);
  nested(r, "motion", c.motion);
  r.numbers("camera_heights_m", c.camera_heights_m);
  r.number("view_radius_m", c.view_radius_m);
  r.number("grasp_view_radius_m", c.grasp_view_radius_m);
  r.number("grasp_radius_m", c.grasp_radius_m);
  r.number("min_gain", c.min_gain);
  r.integer("max_views", c.max_views);
}

void read(FieldReader& r, core::NaivePolicyConfig& c) {
  nested(r, "perception", c.perception);
  nested(r, "goals", c.goals);
  nested(r, "astar", c.astar);
  nested(r, "motion", c.motion);
  r.number("approach_radius_m", c.approach_radius_m);
  r.number("grasp_radius_m", c.grasp_radius_m);
  r.integer("max_views", c.max_views);
}

void read(FieldReader& r, core::RandomPolicyConfig& c) {
  nested(r, "perception", c.perception);
  nested(r, "goals", c.goals);
  nested(r, "astar", c.astar);
  nested(r, "motion", c.motion);
  r.number("grasp_radius_m", c.grasp_radius_m);
  r.number("grasp_mode_min_coverage_rad", c.grasp_mode_min_coverage_rad);
  r.integer("max_views", c.max_views);
  r.uint64("seed", c.seed);
}

constexpr std::array<EnumName<core::VgnGemmKernel>, 5> kKernels{{
    {core::VgnGemmKernel::Best, "best"},
    {core::VgnGemmKernel::Eigen, "eigen"},
    {core::VgnGemmKernel::Avx2, "avx2"},
    {core::VgnGemmKernel::Avx512, "avx512"},
    {core::VgnGemmKernel::Blas, "blas"},
}};

void read(FieldReader& r, core::VgnPostprocessConfig& c) {
  r.number("quality_sigma_voxels", c.quality_sigma_voxels);
  r.integer("surface_band_voxels", c.surface_band_voxels);
  r.number("min_width_voxels", c.min_width_voxels);
  r.number("max_width_voxels", c.max_width_voxels);
  r.number("quality_threshold", c.quality_threshold);
  r.integer("nms_window_voxels", c.nms_window_voxels);
}

void read(FieldReader& r, core::VgnGraspDetectorConfig& c) {
  nested(r, "gripper", c.gripper);
  nested(r, "postprocess", c.postprocess);
  r.number("min_height_above_origin_m", c.min_height_above_origin_m);
  r.number("max_approach_up_z", c.max_approach_up_z);
  r.boolean("reject_top_grasps", c.reject_top_grasps);
  r.number("top_grasp_min_down_z", c.top_grasp_min_down_z);
  r.enumeration("filter_points", c.filter_points, kGraspFilterPoints);
  r.boolean("table_check", c.table_check);
  r.number("table_clearance_m", c.table_clearance_m);
  r.boolean("filter_before_selection", c.filter_before_selection);
}

void read(FieldReader& r, core::VgnNetworkConfig& c) {
  r.integer("num_threads", c.num_threads);
  r.enumeration("kernel", c.kernel, kKernels);
}

template <class T>
void readObject(const json& j, T& c, const std::string& context) {
  FieldReader r(j, context);
  read(r, c);
  r.finish();
  // Some structs (BaseMotionConfig, NaivePolicyConfig) have no validate() in core.
  if constexpr (requires { c.validate(); }) r.validateFields(c.validate());
}

// Works on a copy so `out` is untouched when anything fails.
template <class T>
void load(const json& j, T& out, const std::string& context) {
  T c = out;
  readObject(j, c, context);
  out = std::move(c);
}

template <class T>
void loadDefaults(const json& j, T& out, const std::string& context) {
  T c{};
  load(j, c, context);
  out = std::move(c);
}

}  // namespace

json toJson(const core::InformationGainConfig& c) {
  return {{"pixel_step_px", c.pixel_step_px},
          {"pixel_step_range_m", c.pixel_step_range_m},
          {"pixel_step_rule", enumName(c.pixel_step_rule, kPixelStepRules)},
          {"ray_start_before_box_m", c.ray_start_before_box_m},
          {"ray_end_after_box_m", c.ray_end_after_box_m},
          {"march_step_voxels", c.march_step_voxels},
          {"box_margin_m", vec3Json(c.box_margin_m)},
          {"observed_band_limit", c.observed_band_limit},
          {"num_threads", c.num_threads}};
}

json toJson(const core::GridAStarConfig& c) {
  return {{"inflation_radius_m", c.inflation_radius_m},
          {"treat_unknown_as_free", c.treat_unknown_as_free},
          {"heuristic", enumName(c.heuristic, kHeuristics)},
          {"max_expansions_per_goal", c.max_expansions_per_goal},
          {"max_time_per_goal_s", c.max_time_per_goal_s},
          {"min_solved_goals", c.min_solved_goals},
          {"budget_retry_factor", c.budget_retry_factor},
          {"multi_goal", c.multi_goal},
          {"start_recovery_radius_m", c.start_recovery_radius_m}};
}

json toJson(const core::MomentumConfig& c) {
  return {{"grasp_mode_momentum", c.grasp_mode_momentum},
          {"explore_momentum", c.explore_momentum},
          {"deadlock_azimuth_rad", c.deadlock_azimuth_rad},
          {"deadlock_min_progress_m", c.deadlock_min_progress_m}};
}

json toJson(const core::GraspStabilityConfig& c) {
  return {{"window_steps", c.window_steps},
          {"quality_threshold", c.quality_threshold},
          {"match_radius_vox", c.match_radius_vox},
          {"rule", enumName(c.rule, kStabilityRules)}};
}

json toJson(const core::SupportPlaneConfig& c) {
  return {{"search_below_m", c.search_below_m},
          {"search_above_m", c.search_above_m},
          {"height_bin_m", c.height_bin_m},
          {"plane_tolerance_m", c.plane_tolerance_m},
          {"cell_m", c.cell_m},
          {"grid_half_size_m", c.grid_half_size_m},
          {"min_cell_points", c.min_cell_points},
          {"min_plane_points", c.min_plane_points},
          {"pixel_stride", c.pixel_stride}};
}

json toJson(const core::PerceptionConfig& c) {
  return {{"tsdf", toJson(c.tsdf)},
          {"navigation", toJson(c.navigation)},
          {"stability", toJson(c.stability)},
          {"support_plane", toJson(c.support_plane)},
          {"base_free_radius_m", c.base_free_radius_m},
          {"top_grasp_max_angle_rad", c.top_grasp_max_angle_rad}};
}

json toJson(const core::PathUtilityConfig& c) {
  return {{"grasp_choice", enumName(c.grasp_choice, kGraspChoices)},
          {"distance_weighting", c.distance_weighting},
          {"min_distance_m", c.min_distance_m},
          {"min_exec_length_m", c.min_exec_length_m},
          {"best_height_per_position", c.best_height_per_position},
          {"reach_yaw_count", c.reach_yaw_count},
          {"reach_yaw_span_rad", c.reach_yaw_span_rad}};
}

json toJson(const core::GripperModel& c) {
  return {{"max_opening_m", c.max_opening_m},
          {"finger_depth_m", c.finger_depth_m},
          {"fingertip_past_centre_m", c.fingertip_past_centre_m},
          {"finger_thickness_m", c.finger_thickness_m},
          {"finger_width_m", c.finger_width_m},
          {"palm_depth_m", c.palm_depth_m},
          {"palm_width_m", c.palm_width_m},
          {"min_finger_clearance_m", c.min_finger_clearance_m}};
}

json toJson(const core::TargetSegmentationConfig& c) {
  return {{"min_component_voxels", c.min_component_voxels}};
}

json toJson(const core::AntipodalGraspDetectorConfig& c) {
  return {{"gripper", toJson(c.gripper)},
          {"friction_coefficient", c.friction_coefficient},
          {"min_width_m", c.min_width_m},
          {"approach_count", c.approach_count},
          {"support_spacing_vox", c.support_spacing_vox},
          {"unobserved_surface_credit", c.unobserved_surface_credit},
          {"body_sample_spacing_vox", c.body_sample_spacing_vox},
          {"approach_sectors", c.approach_sectors},
          {"label_radius_vox", c.label_radius_vox},
          {"smoothing_sigma_vox", c.smoothing_sigma_vox},
          {"mask_distance_m", c.mask_distance_m},
          {"quality_threshold", c.quality_threshold},
          {"nms_size_vox", c.nms_size_vox},
          {"min_height_above_origin_m", c.min_height_above_origin_m},
          {"max_approach_up_z", c.max_approach_up_z},
          {"reject_top_grasps", c.reject_top_grasps},
          {"top_grasp_min_down_z", c.top_grasp_min_down_z},
          {"filter_points", enumName(c.filter_points, kGraspFilterPoints)},
          {"table_check", c.table_check},
          {"table_clearance_m", c.table_clearance_m},
          {"surface_stride", c.surface_stride},
          {"target_contacts_only", c.target_contacts_only},
          {"target_segmentation", toJson(c.target_segmentation)}};
}

json toJson(const core::BaseGoalConfig& c) {
  return {{"num_goals", c.num_goals},
          {"explore_radius_m", c.explore_radius_m},
          {"grasp_radius_m", c.grasp_radius_m},
          {"first_azimuth_rad", c.first_azimuth_rad},
          {"footprint_radius_m", c.footprint_radius_m},
          {"treat_unknown_as_free", c.treat_unknown_as_free},
          {"require_free_diagonal_neighbour", c.require_free_diagonal_neighbour}};
}

json toJson(const core::BaseMotionConfig& c) {
  return {{"max_step_m", c.max_step_m}, {"lookahead_cells", c.lookahead_cells}};
}

json toJson(const core::PathViewConfig& c) {
  return {{"sampling", enumName(c.sampling, kViewSamplings)},
          {"every_k_cells", c.every_k_cells},
          {"every_distance_m", c.every_distance_m},
          {"azimuth_step_rad", c.azimuth_step_rad},
          {"include_start", c.include_start},
          {"camera_heights_m", c.camera_heights_m},
          {"camera_forward_m", c.camera_forward_m},
          {"camera_left_m", c.camera_left_m},
          {"min_ig_distance_m", c.min_ig_distance_m},
          {"min_target_distance_m", c.min_target_distance_m}};
}

json toJson(const core::ExecCheckConfig& c) {
  return {{"enabled", c.enabled}, {"max_checks_per_goal", c.max_checks_per_goal}};
}

json toJson(const core::ObservedWorldConfig& c) {
  return {{"table_thickness_m", c.table_thickness_m}, {"obstacle_radius_m", c.obstacle_radius_m}};
}

json toJson(const core::ActPerMoMaConfig& c) {
  return {{"perception", toJson(c.perception)},
          {"goals", toJson(c.goals)},
          {"astar", toJson(c.astar)},
          {"views", toJson(c.views)},
          {"ig", toJson(c.ig)},
          {"utility", toJson(c.utility)},
          {"momentum", toJson(c.momentum)},
          {"motion", toJson(c.motion)},
          {"exec_check", toJson(c.exec_check)},
          {"observed_world", toJson(c.observed_world)},
          {"ig_weight", c.ig_weight},
          {"exec_weight", c.exec_weight},
          {"grasp_mode_min_coverage_rad", c.grasp_mode_min_coverage_rad},
          {"exec_threshold", c.exec_threshold},
          {"arm_activation_radius_m", c.arm_activation_radius_m},
          {"max_views", c.max_views},
          {"ig_only", c.ig_only},
          {"ig_only_grasp_radius_m", c.ig_only_grasp_radius_m},
          {"no_weights", c.no_weights},
          {"activate_on_any_reach", c.activate_on_any_reach}};
}

json toJson(const core::BreyerPolicyConfig& c) {
  return {{"perception", toJson(c.perception)},
          {"goals", toJson(c.goals)},
          {"astar", toJson(c.astar)},
          {"ig", toJson(c.ig)},
          {"motion", toJson(c.motion)},
          {"camera_heights_m", c.camera_heights_m},
          {"view_radius_m", c.view_radius_m},
          {"grasp_view_radius_m", c.grasp_view_radius_m},
          {"grasp_radius_m", c.grasp_radius_m},
          {"min_gain", c.min_gain},
          {"max_views", c.max_views}};
}

json toJson(const core::NaivePolicyConfig& c) {
  return {{"perception", toJson(c.perception)},
          {"goals", toJson(c.goals)},
          {"astar", toJson(c.astar)},
          {"motion", toJson(c.motion)},
          {"approach_radius_m", c.approach_radius_m},
          {"grasp_radius_m", c.grasp_radius_m},
          {"max_views", c.max_views}};
}

json toJson(const core::RandomPolicyConfig& c) {
  return {{"perception", toJson(c.perception)},
          {"goals", toJson(c.goals)},
          {"astar", toJson(c.astar)},
          {"motion", toJson(c.motion)},
          {"grasp_radius_m", c.grasp_radius_m},
          {"grasp_mode_min_coverage_rad", c.grasp_mode_min_coverage_rad},
          {"max_views", c.max_views},
          {"seed", c.seed}};
}

// Top level: from the in-class defaults, errors named after the struct.
void fromJson(const json& j, core::InformationGainConfig& out) {
  loadDefaults(j, out, "InformationGainConfig");
}
void fromJson(const json& j, core::GridAStarConfig& out) {
  loadDefaults(j, out, "GridAStarConfig");
}
void fromJson(const json& j, core::MomentumConfig& out) { loadDefaults(j, out, "MomentumConfig"); }
void fromJson(const json& j, core::GraspStabilityConfig& out) {
  loadDefaults(j, out, "GraspStabilityConfig");
}
void fromJson(const json& j, core::PerceptionConfig& out) {
  loadDefaults(j, out, "PerceptionConfig");
}
void fromJson(const json& j, core::PathUtilityConfig& out) {
  loadDefaults(j, out, "PathUtilityConfig");
}
void fromJson(const json& j, core::GripperModel& out) { loadDefaults(j, out, "GripperModel"); }
void fromJson(const json& j, core::AntipodalGraspDetectorConfig& out) {
  loadDefaults(j, out, "AntipodalGraspDetectorConfig");
}
void fromJson(const json& j, core::BaseGoalConfig& out) { loadDefaults(j, out, "BaseGoalConfig"); }
void fromJson(const json& j, core::BaseMotionConfig& out) {
  loadDefaults(j, out, "BaseMotionConfig");
}
void fromJson(const json& j, core::PathViewConfig& out) { loadDefaults(j, out, "PathViewConfig"); }
void fromJson(const json& j, core::ActPerMoMaConfig& out) {
  loadDefaults(j, out, "ActPerMoMaConfig");
}
void fromJson(const json& j, core::BreyerPolicyConfig& out) {
  loadDefaults(j, out, "BreyerPolicyConfig");
}
void fromJson(const json& j, core::NaivePolicyConfig& out) {
  loadDefaults(j, out, "NaivePolicyConfig");
}
void fromJson(const json& j, core::RandomPolicyConfig& out) {
  loadDefaults(j, out, "RandomPolicyConfig");
}

// Embedded: from out's current values, errors named after `context`.
void fromJson(const json& j, core::TsdfVolumeConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::NavigationMapConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::InformationGainConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::GridAStarConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::MomentumConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::GraspStabilityConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::PerceptionConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::PathUtilityConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::GripperModel& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::AntipodalGraspDetectorConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::BaseGoalConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::BaseMotionConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::PathViewConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::ActPerMoMaConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::BreyerPolicyConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::NaivePolicyConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::RandomPolicyConfig& out, const std::string& context) {
  load(j, out, context);
}

json toJson(const core::VgnPostprocessConfig& c) {
  return {{"quality_sigma_voxels", c.quality_sigma_voxels},
          {"surface_band_voxels", c.surface_band_voxels},
          {"min_width_voxels", c.min_width_voxels},
          {"max_width_voxels", c.max_width_voxels},
          {"quality_threshold", c.quality_threshold},
          {"nms_window_voxels", c.nms_window_voxels}};
}

json toJson(const core::VgnGraspDetectorConfig& c) {
  return {{"gripper", toJson(c.gripper)},
          {"postprocess", toJson(c.postprocess)},
          {"min_height_above_origin_m", c.min_height_above_origin_m},
          {"max_approach_up_z", c.max_approach_up_z},
          {"reject_top_grasps", c.reject_top_grasps},
          {"top_grasp_min_down_z", c.top_grasp_min_down_z},
          {"filter_points", enumName(c.filter_points, kGraspFilterPoints)},
          {"table_check", c.table_check},
          {"table_clearance_m", c.table_clearance_m},
          {"filter_before_selection", c.filter_before_selection}};
}

json toJson(const core::VgnNetworkConfig& c) {
  return {{"num_threads", c.num_threads}, {"kernel", enumName(c.kernel, kKernels)}};
}

void fromJson(const json& j, core::VgnPostprocessConfig& out) {
  loadDefaults(j, out, "VgnPostprocessConfig");
}
void fromJson(const json& j, core::VgnGraspDetectorConfig& out) {
  loadDefaults(j, out, "VgnGraspDetectorConfig");
}
void fromJson(const json& j, core::VgnNetworkConfig& out) {
  loadDefaults(j, out, "VgnNetworkConfig");
}

void fromJson(const json& j, core::VgnPostprocessConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::VgnGraspDetectorConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::VgnNetworkConfig& out, const std::string& context) {
  load(j, out, context);
}

}  // namespace apm::io
