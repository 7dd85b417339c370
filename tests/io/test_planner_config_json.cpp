// JSON (de)serialisation of the planner's config structs (io/planner_config_json.hpp).
// Generic checks run over every leaf of every struct's JSON (so a field added to core without
// a serialiser, or read under another name, fails here); targeted checks pin the error texts.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>
#include <unistd.h>

#include "apm/io/config_json.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/json/json_error.hpp"

namespace apm::io {
namespace {

using nlohmann::json;
using Path = std::vector<std::string>;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const apm::json::JsonError& e) {
    return e.what();
  }
  return "";
}

template <class T>
std::string loadError(const json& j) {
  return errorOf([&] { (void)fromJson<T>(j); });
}

// Number of members of an aggregate: the most initialisers T{...} accepts (each converts to
// anything). Compared with the number of keys toJson writes.
struct AnyField {
  template <class T>
  operator T() const;  // declared only: used in unevaluated requires-expressions
};
template <class T, class... Fields>
constexpr std::size_t fieldCount() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; })
    return fieldCount<T, Fields..., AnyField>();
  else
    return sizeof...(Fields);
}
struct CounterProbe {
  int a = 0;
  core::GripperModel b;
  std::vector<double> c;
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  core::ViewSampling e = core::ViewSampling::EveryKCells;
  bool f = false;
};
static_assert(fieldCount<CounterProbe>() == 6);
static_assert(fieldCount<core::BaseMotionConfig>() == 2);

// ---- JSON tree helpers ----------------------------------------------------------------------

std::string dotted(const std::string& root, const Path& p) {
  std::string s = root;
  for (const std::string& k : p) s += "." + k;
  return s;
}

// Paths of all non-object values (arrays count as values).
void leafPaths(const json& j, Path& prefix, std::vector<Path>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    prefix.push_back(it.key());
    if (it->is_object())
      leafPaths(*it, prefix, out);
    else
      out.push_back(prefix);
    prefix.pop_back();
  }
}
std::vector<Path> leafPaths(const json& j) {
  std::vector<Path> out;
  Path prefix;
  leafPaths(j, prefix, out);
  return out;
}
// Paths of all objects, the root ({}) included.
void objectPaths(const json& j, Path& prefix, std::vector<Path>& out) {
  out.push_back(prefix);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it->is_object()) {
      prefix.push_back(it.key());
      objectPaths(*it, prefix, out);
      prefix.pop_back();
    }
}
std::vector<Path> objectPaths(const json& j) {
  std::vector<Path> out;
  Path prefix;
  objectPaths(j, prefix, out);
  return out;
}

const json& valueAt(const json& j, const Path& p) {
  const json* v = &j;
  for (const std::string& k : p) v = &v->at(k);
  return *v;
}
// The JSON {p0: {p1: ... value}}: only this one field given.
json only(const Path& p, json value) {
  for (auto it = p.rbegin(); it != p.rend(); ++it) value = json{{*it, std::move(value)}};
  return value;
}

// What the reader says when the default's JSON type is given something else.
std::string wrongTypeMessage(const json& d) {
  if (d.is_boolean()) return "expected true or false";
  if (d.is_number_unsigned()) return "expected a non-negative integer";
  if (d.is_number_integer()) return "expected an integer";
  if (d.is_number()) return "expected a number";
  if (d.is_string()) return "expected a string (one of: ";
  if (d.is_array()) return "expected an array of ";
  return "?";
}
json wrongTypeValue(const json& d) {
  if (d.is_boolean()) return 1;
  if (d.is_number_integer()) return 2.5;  // neither integer nor string fits these
  if (d.is_number()) return "text";
  if (d.is_string()) return false;
  return "text";  // arrays
}

// Everything the scheme promises, for one struct: `changed` must differ from the defaults in
// every field and every field must be valid on its own with the other defaults.
template <class T>
void checkStruct(const std::string& name, const T& changed) {
  SCOPED_TRACE(name);
  const T defaults{};
  const json dj = toJson(defaults);
  const json cj = toJson(changed);

  // Every member is written (a field added to core without a serialiser shows up here).
  EXPECT_EQ(dj.size(), fieldCount<T>());

  // Defaults and the changed struct round-trip, also through text.
  EXPECT_EQ(fromJson<T>(dj), defaults);
  EXPECT_EQ(fromJson<T>(cj), changed);
  EXPECT_EQ(fromJson<T>(json::parse(cj.dump())), changed);
  EXPECT_EQ(fromJson<T>(json::object()), defaults);

  const std::vector<Path> leaves = leafPaths(dj);
  ASSERT_EQ(leafPaths(cj), leaves);
  for (const Path& p : leaves) {
    SCOPED_TRACE(dotted(name, p));
    const json& d = valueAt(dj, p);
    // The changed struct really changes this field (else its round trip proves nothing).
    EXPECT_NE(valueAt(cj, p), d);
    // Partial JSON: this field alone is set, all others keep their defaults.
    json want = dj;
    {
      json* v = &want;
      for (const std::string& k : p) v = &(*v)[k];
      *v = valueAt(cj, p);
    }
    EXPECT_EQ(toJson(fromJson<T>(only(p, valueAt(cj, p)))), want);
    // Wrong type: named with its full path.
    const std::string err = loadError<T>(only(p, wrongTypeValue(d)));
    EXPECT_EQ(err.rfind(dotted(name, p) + ": " + wrongTypeMessage(d), 0), 0u) << err;
  }
  for (const Path& p : objectPaths(dj)) {
    SCOPED_TRACE(dotted(name, p));
    // Unknown field in this object.
    Path bogus = p;
    bogus.push_back("no_such_field");
    EXPECT_EQ(loadError<T>(only(bogus, 1)), dotted(name, bogus) + ": unknown field");
    if (!p.empty()) {
      EXPECT_EQ(loadError<T>(only(p, 5)), dotted(name, p) + ": expected a JSON object");
    }
  }
  EXPECT_EQ(loadError<T>(json::array()), name + ": expected a JSON object");
}

// ---- One changed value per field (valid alone and together) -------------------------------

core::TsdfVolumeConfig changedTsdf() {
  core::TsdfVolumeConfig c;
  c.size_m = 0.4;
  c.resolution = 64;
  c.truncation_m = 0.04;
  c.num_threads = 2;
  return c;
}

core::NavigationMapConfig changedNavigation() {
  core::NavigationMapConfig c;
  c.size_m = 6.0;
  c.cell_m = 0.1;
  c.centre_W = {1.5, -2.0};
  c.min_z_m = -0.5;
  c.max_z_m = 2.4;
  c.voxel_z_m = 0.1;
  c.floor_max_z_m = 0.04;
  c.min_obstacle_z_m = 0.1;
  c.max_obstacle_z_m = 1.6;
  c.max_range_m = 4.0;
  c.pixel_stride = 3;
  c.surface_fill_max_gap_m = 0.2;
  c.log_odds_hit = 1.25f;
  c.log_odds_miss = -0.5f;
  c.log_odds_min = -2.5f;
  c.log_odds_max = 3.0f;
  c.occupied_log_odds = 0.25f;
  c.free_log_odds = -0.25f;
  return c;
}

core::GraspStabilityConfig changedStability() {
  core::GraspStabilityConfig c;
  c.window_steps = 3;
  c.quality_threshold = 0.9;
  c.match_radius_vox = 2;
  c.rule = core::GraspStabilityConfig::Rule::kEveryStep;
  return c;
}

core::SupportPlaneConfig changedSupportPlane() {
  core::SupportPlaneConfig c;
  c.search_below_m = 0.12;
  c.search_above_m = 0.02;
  c.height_bin_m = 0.004;
  c.plane_tolerance_m = 0.015;
  c.cell_m = 0.05;
  c.grid_half_size_m = 1.2;
  c.min_cell_points = 3;
  c.min_plane_points = 40;
  c.pixel_stride = 3;
  return c;
}

core::PerceptionConfig changedPerception() {
  core::PerceptionConfig c;
  c.tsdf = changedTsdf();
  c.navigation = changedNavigation();
  c.stability = changedStability();
  c.support_plane = changedSupportPlane();
  c.base_free_radius_m = 0.3;
  c.top_grasp_max_angle_rad = 0.5;
  return c;
}

// `base`: the enclosing struct's default (ActPerMoMaConfig's differs in pixel_step_rule).
core::InformationGainConfig changedIg(const core::InformationGainConfig& base = {}) {
  core::InformationGainConfig c = base;
  c.pixel_step_px = 2.0;
  c.pixel_step_range_m = 1.5;
  c.pixel_step_rule = base.pixel_step_rule == core::PixelStepRule::FixedRange
                          ? core::PixelStepRule::PerView
                          : core::PixelStepRule::FixedRange;
  c.ray_start_before_box_m = 0.25;
  c.ray_end_after_box_m = 0.15;
  c.march_step_voxels = 1.0;
  c.box_margin_m = {0.05, 0.06, 0.07};
  c.observed_band_limit = 1.5;
  c.num_threads = 3;
  return c;
}

core::GridAStarConfig changedAStar() {
  core::GridAStarConfig c;
  c.inflation_radius_m = 0.3;
  c.treat_unknown_as_free = false;
  c.heuristic = core::GridHeuristic::Octile;
  c.max_expansions_per_goal = 123456789012;  // beyond int32: the reader keeps 64 bits
  c.max_time_per_goal_s = 0.0;
  c.min_solved_goals = 2;
  c.budget_retry_factor = 3.0;
  c.multi_goal = true;
  c.start_recovery_radius_m = 0.25;
  return c;
}

core::MomentumConfig changedMomentum() {
  core::MomentumConfig c;
  c.grasp_mode_momentum = 900.0;
  c.explore_momentum = 450.0;
  c.deadlock_azimuth_rad = 0.02;
  c.deadlock_min_progress_m = 0.01;
  return c;
}

core::PathUtilityConfig changedUtility() {
  core::PathUtilityConfig c;
  c.grasp_choice = core::GraspChoice::BestQualityReachable;
  c.distance_weighting = false;
  c.min_distance_m = 0.4;
  c.min_exec_length_m = 0.05;
  c.best_height_per_position = false;
  c.reach_yaw_count = 3;
  c.reach_yaw_span_rad = 2.0;
  return c;
}

core::GripperModel changedGripper() {
  core::GripperModel c;
  c.max_opening_m = 0.09;
  c.finger_depth_m = 0.06;
  c.fingertip_past_centre_m = 0.025;
  c.finger_thickness_m = 0.012;
  c.finger_width_m = 0.025;
  c.palm_depth_m = 0.035;
  c.palm_width_m = 0.045;
  c.min_finger_clearance_m = 0.003;
  return c;
}

core::AntipodalGraspDetectorConfig changedDetector() {
  core::AntipodalGraspDetectorConfig c;
  c.gripper = changedGripper();
  c.friction_coefficient = 0.6;
  c.min_width_m = 0.015;
  c.approach_count = 8;
  c.support_spacing_vox = 1.5;
  c.unobserved_surface_credit = 0.5;
  c.body_sample_spacing_vox = 0.75;
  c.approach_sectors = 4;
  c.label_radius_vox = 1;
  c.smoothing_sigma_vox = 1.5;
  c.mask_distance_m = 0.05;
  c.quality_threshold = 0.7;
  c.nms_size_vox = 5;
  c.min_height_above_origin_m = 0.02;
  c.max_approach_up_z = 0.1;
  c.reject_top_grasps = true;
  c.top_grasp_min_down_z = 0.8;
  c.filter_points = core::GraspFilterPoints::ContactCentre;
  c.table_check = true;
  c.table_clearance_m = 0.005;
  c.surface_stride = 2;
  c.target_contacts_only = false;
  c.target_segmentation.min_component_voxels = 6;
  return c;
}

core::BaseGoalConfig changedGoals() {
  core::BaseGoalConfig c;
  c.num_goals = 12;
  c.explore_radius_m = 1.2;
  c.grasp_radius_m = 0.8;
  c.first_azimuth_rad = 0.1;
  c.footprint_radius_m = 0.3;
  c.treat_unknown_as_free = false;
  c.require_free_diagonal_neighbour = false;
  return c;
}

core::BaseMotionConfig changedMotion() {
  core::BaseMotionConfig c;
  c.max_step_m = 0.25;
  c.lookahead_cells = 4;
  return c;
}

core::PathViewConfig changedViews() {
  core::PathViewConfig c;
  c.sampling = core::ViewSampling::EveryAzimuthStep;
  c.every_k_cells = 4;
  c.every_distance_m = 0.5;
  c.azimuth_step_rad = 0.3;
  c.include_start = true;
  c.camera_heights_m = {1.1, 1.3, 1.4};
  c.camera_forward_m = 0.2;
  c.camera_left_m = 0.022;
  c.min_ig_distance_m = 0.25;
  c.min_target_distance_m = 0.1;
  return c;
}

core::ActPerMoMaConfig changedActPerMoMa() {
  core::ActPerMoMaConfig c;
  c.perception = changedPerception();
  c.goals = changedGoals();
  c.astar = changedAStar();
  c.views = changedViews();
  c.ig = changedIg(c.ig);
  c.utility = changedUtility();
  c.momentum = changedMomentum();
  c.motion = changedMotion();
  c.exec_check.enabled = false;
  c.exec_check.max_checks_per_goal = 7;
  c.observed_world.table_thickness_m = 0.05;
  c.observed_world.obstacle_radius_m = 1.4;
  c.ig_weight = 0.5;
  c.exec_weight = 0.8;
  c.grasp_mode_min_coverage_rad = 0.5;
  c.exec_threshold = 0.1;
  c.arm_activation_radius_m = 0.15;
  c.max_views = 20;
  c.ig_only = true;
  c.ig_only_grasp_radius_m = 0.9;
  c.no_weights = true;
  c.activate_on_any_reach = true;
  return c;
}

core::BreyerPolicyConfig changedBreyer() {
  core::BreyerPolicyConfig c;
  c.perception = changedPerception();
  c.goals = changedGoals();
  c.astar = changedAStar();
  c.ig = changedIg(c.ig);
  c.motion = changedMotion();
  c.camera_heights_m = {1.1, 1.3};
  c.view_radius_m = 1.1;
  c.grasp_view_radius_m = 0.9;
  c.grasp_radius_m = 0.8;
  c.min_gain = 20.0;
  c.max_views = 25;
  return c;
}

core::NaivePolicyConfig changedNaive() {
  core::NaivePolicyConfig c;
  c.perception = changedPerception();
  c.goals = changedGoals();
  c.astar = changedAStar();
  c.motion = changedMotion();
  c.approach_radius_m = 0.8;
  c.grasp_radius_m = 0.9;
  c.max_views = 25;
  return c;
}

core::RandomPolicyConfig changedRandom() {
  core::RandomPolicyConfig c;
  c.perception = changedPerception();
  c.goals = changedGoals();
  c.astar = changedAStar();
  c.motion = changedMotion();
  c.grasp_radius_m = 0.9;
  c.grasp_mode_min_coverage_rad = 0.5;
  c.max_views = 25;
  c.seed = std::numeric_limits<std::uint64_t>::max();  // the full unsigned range survives
  return c;
}

// ---- Generic checks, per struct --------------------------------------------------------------

TEST(PlannerConfigJson, InformationGainConfig) {
  checkStruct("InformationGainConfig", changedIg());
}
TEST(PlannerConfigJson, GridAStarConfig) { checkStruct("GridAStarConfig", changedAStar()); }
TEST(PlannerConfigJson, MomentumConfig) { checkStruct("MomentumConfig", changedMomentum()); }
TEST(PlannerConfigJson, GraspStabilityConfig) {
  checkStruct("GraspStabilityConfig", changedStability());
}
TEST(PlannerConfigJson, PerceptionConfig) { checkStruct("PerceptionConfig", changedPerception()); }
TEST(PlannerConfigJson, PathUtilityConfig) { checkStruct("PathUtilityConfig", changedUtility()); }
TEST(PlannerConfigJson, GripperModel) { checkStruct("GripperModel", changedGripper()); }
TEST(PlannerConfigJson, AntipodalGraspDetectorConfig) {
  checkStruct("AntipodalGraspDetectorConfig", changedDetector());
}
TEST(PlannerConfigJson, BaseGoalConfig) { checkStruct("BaseGoalConfig", changedGoals()); }
TEST(PlannerConfigJson, BaseMotionConfig) { checkStruct("BaseMotionConfig", changedMotion()); }
TEST(PlannerConfigJson, PathViewConfig) { checkStruct("PathViewConfig", changedViews()); }
TEST(PlannerConfigJson, ActPerMoMaConfig) { checkStruct("ActPerMoMaConfig", changedActPerMoMa()); }
TEST(PlannerConfigJson, BreyerPolicyConfig) { checkStruct("BreyerPolicyConfig", changedBreyer()); }
TEST(PlannerConfigJson, NaivePolicyConfig) { checkStruct("NaivePolicyConfig", changedNaive()); }
TEST(PlannerConfigJson, RandomPolicyConfig) { checkStruct("RandomPolicyConfig", changedRandom()); }

// ---- Targeted checks -------------------------------------------------------------------------

TEST(PlannerConfigJson, WrongTypeMessages) {
  EXPECT_EQ(loadError<core::MomentumConfig>(json{{"explore_momentum", "high"}}),
            "MomentumConfig.explore_momentum: expected a number");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"ig", {{"num_threads", 1.5}}}}),
            "ActPerMoMaConfig.ig.num_threads: expected an integer");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(
                json{{"perception", {{"navigation", {{"centre_W", {1.0}}}}}}}),
            "ActPerMoMaConfig.perception.navigation.centre_W: expected an array of 2 numbers");
  EXPECT_EQ(loadError<core::InformationGainConfig>(json{{"box_margin_m", {0.1, 0.1}}}),
            "InformationGainConfig.box_margin_m: expected an array of 3 numbers");
  EXPECT_EQ(loadError<core::PathViewConfig>(json{{"camera_heights_m", {1.0, "high"}}}),
            "PathViewConfig.camera_heights_m: expected an array of numbers");
  EXPECT_EQ(loadError<core::NaivePolicyConfig>(json{{"goals", {{"treat_unknown_as_free", "yes"}}}}),
            "NaivePolicyConfig.goals.treat_unknown_as_free: expected true or false");
  EXPECT_EQ(loadError<core::RandomPolicyConfig>(json{{"seed", -1}}),
            "RandomPolicyConfig.seed: expected a non-negative integer");
  EXPECT_EQ(
      loadError<core::GridAStarConfig>(json{{"max_expansions_per_goal", 9223372036854775808ull}}),
      "GridAStarConfig.max_expansions_per_goal: out of range");
  EXPECT_EQ(loadError<core::BaseGoalConfig>(json{{"num_goals", 4294967296ll}}),
            "BaseGoalConfig.num_goals: out of range");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"motion", {{"lookahead_cells", true}}}}),
            "ActPerMoMaConfig.motion.lookahead_cells: expected an integer");
}

TEST(PlannerConfigJson, UnknownFieldMessages) {
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"ig_wieght", 0.3}}),
            "ActPerMoMaConfig.ig_wieght: unknown field");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"ig", {{"max_range_m", 3.0}}}}),
            "ActPerMoMaConfig.ig.max_range_m: unknown field");
  EXPECT_EQ(
      loadError<core::BreyerPolicyConfig>(json{{"perception", {{"tsdf", {{"voxel_m", 0.01}}}}}}),
      "BreyerPolicyConfig.perception.tsdf.voxel_m: unknown field");
  EXPECT_EQ(loadError<core::AntipodalGraspDetectorConfig>(json{{"gripper", {{"opening_m", 0.1}}}}),
            "AntipodalGraspDetectorConfig.gripper.opening_m: unknown field");
}

TEST(PlannerConfigJson, OutOfRangeNamesTheFieldPath) {
  // Messages that start with the field ("x must be ...") put it into the path.
  EXPECT_EQ(loadError<core::InformationGainConfig>(json{{"march_step_voxels", 9.0}}),
            "InformationGainConfig.march_step_voxels: march_step_voxels must be in [0.01, 8]");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"ig", {{"march_step_voxels", 9.0}}}}),
            "ActPerMoMaConfig.ig.march_step_voxels: march_step_voxels must be in [0.01, 8]");
  EXPECT_EQ(loadError<core::GridAStarConfig>(json{{"budget_retry_factor", 0.5}}),
            "GridAStarConfig.budget_retry_factor: budget_retry_factor must be >= 1");
  EXPECT_EQ(loadError<core::GraspStabilityConfig>(json{{"window_steps", 0}}),
            "GraspStabilityConfig.window_steps: window_steps must be in [1, 1000]");
  EXPECT_EQ(loadError<core::GripperModel>(json{{"fingertip_past_centre_m", 0.06}}),
            "GripperModel.fingertip_past_centre_m: fingertip_past_centre_m must be in (0, "
            "finger_depth_m)");
  EXPECT_EQ(
      loadError<core::AntipodalGraspDetectorConfig>(json{{"gripper", {{"palm_width_m", 0.0}}}}),
      "AntipodalGraspDetectorConfig.gripper.palm_width_m: palm_width_m must be positive");
  EXPECT_EQ(
      loadError<core::AntipodalGraspDetectorConfig>(json{{"min_width_m", 0.1}}),
      "AntipodalGraspDetectorConfig.min_width_m: min_width_m must be in [0, gripper max width)");
  EXPECT_EQ(loadError<core::BaseGoalConfig>(json{{"num_goals", 0}}),
            "BaseGoalConfig.num_goals: num_goals must be in [1, 3600]");
  EXPECT_EQ(loadError<core::PathViewConfig>(json{{"camera_heights_m", json::array()}}),
            "PathViewConfig.camera_heights_m: camera_heights_m must not be empty");
  EXPECT_EQ(loadError<core::BreyerPolicyConfig>(json{{"ig", {{"march_step_voxels", 9.0}}}}),
            "BreyerPolicyConfig.ig.march_step_voxels: march_step_voxels must be in [0.01, 8]");
  EXPECT_EQ(loadError<core::BreyerPolicyConfig>(json{{"min_gain", -1.0}}),
            "BreyerPolicyConfig.min_gain: out of range");
  EXPECT_EQ(loadError<core::RandomPolicyConfig>(json{{"grasp_mode_min_coverage_rad", -0.1}}),
            "RandomPolicyConfig.grasp_mode_min_coverage_rad: out of range");
  EXPECT_EQ(loadError<core::NaivePolicyConfig>(
                json{{"perception", {{"top_grasp_max_angle_rad", 2.0}}}}),
            "NaivePolicyConfig.perception.top_grasp_max_angle_rad: out of range");
  EXPECT_EQ(loadError<core::NaivePolicyConfig>(json{{"astar", {{"inflation_radius_m", -1.0}}}}),
            "NaivePolicyConfig.astar.inflation_radius_m: inflation_radius_m must be >= 0");
  EXPECT_EQ(loadError<core::RandomPolicyConfig>(
                json{{"perception", {{"stability", {{"quality_threshold", 2.0}}}}}}),
            "RandomPolicyConfig.perception.stability.quality_threshold: quality_threshold must be "
            "in [0, 1]");
  EXPECT_EQ(loadError<core::PerceptionConfig>(json{{"tsdf", {{"resolution", 1}}}}),
            "PerceptionConfig.tsdf.resolution: resolution must be in [2, 512]");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(
                json{{"perception", {{"navigation", {{"surface_fill_max_gap_m", -0.1}}}}}}),
            "ActPerMoMaConfig.perception.navigation.surface_fill_max_gap_m: surface_fill_max_gap_m "
            "must be >= 0");
  // Bare name lists ("max_views ") read "out of range"; the others follow.
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"max_views", 0}}),
            "ActPerMoMaConfig.max_views: out of range");
  EXPECT_EQ(loadError<core::MomentumConfig>(json{{"explore_momentum", -1.0}}),
            "MomentumConfig.explore_momentum: out of range");
  EXPECT_EQ(loadError<core::PerceptionConfig>(json{{"base_free_radius_m", -1.0}}),
            "PerceptionConfig.base_free_radius_m: out of range");
  EXPECT_EQ(
      loadError<core::PathUtilityConfig>(json{{"min_distance_m", 0.0}, {"reach_yaw_count", 0}}),
      "PathUtilityConfig.min_distance_m: out of range (also out of range: reach_yaw_count)");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"utility", {{"reach_yaw_count", 0}}}}),
            "ActPerMoMaConfig.utility.reach_yaw_count: out of range");
  // BaseMotionConfig has no validate(); ActPerMoMaConfig's checks its step ("motion.max_step_m").
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"motion", {{"max_step_m", 0.0}}}}),
            "ActPerMoMaConfig.motion.max_step_m: out of range");
  // A rule over several fields that names none first keeps the struct's path.
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(
                json{{"perception", {{"navigation", {{"voxel_z_m", 0.001}}}}}}),
            "ActPerMoMaConfig.perception.navigation: (max_z_m - min_z_m) / voxel_z_m must be in "
            "[1, 1024]");
}

TEST(PlannerConfigJson, EnumsAreLowercaseNames) {
  EXPECT_EQ(toJson(core::InformationGainConfig{})["pixel_step_rule"], "fixed_range");
  EXPECT_EQ(toJson(core::ActPerMoMaConfig{})["ig"]["pixel_step_rule"], "per_view");
  EXPECT_EQ(toJson(core::GridAStarConfig{})["heuristic"], "euclidean");
  EXPECT_EQ(toJson(core::PathViewConfig{})["sampling"], "every_distance");
  EXPECT_EQ(toJson(core::GraspStabilityConfig{})["rule"], "window_mean");

  // Every name reads back as its enumerator.
  for (const auto& [name, value] : std::vector<std::pair<std::string, core::PixelStepRule>>{
           {"fixed_range", core::PixelStepRule::FixedRange},
           {"per_view", core::PixelStepRule::PerView}})
    EXPECT_EQ(
        fromJson<core::InformationGainConfig>(json{{"pixel_step_rule", name}}).pixel_step_rule,
        value);
  for (const auto& [name, value] : std::vector<std::pair<std::string, core::GridHeuristic>>{
           {"euclidean", core::GridHeuristic::Euclidean}, {"octile", core::GridHeuristic::Octile}})
    EXPECT_EQ(fromJson<core::GridAStarConfig>(json{{"heuristic", name}}).heuristic, value);
  for (const auto& [name, value] : std::vector<std::pair<std::string, core::ViewSampling>>{
           {"every_k_cells", core::ViewSampling::EveryKCells},
           {"every_distance", core::ViewSampling::EveryDistance},
           {"every_azimuth_step", core::ViewSampling::EveryAzimuthStep}})
    EXPECT_EQ(fromJson<core::PathViewConfig>(json{{"sampling", name}}).sampling, value);
  using Rule = core::GraspStabilityConfig::Rule;
  for (const auto& [name, value] : std::vector<std::pair<std::string, Rule>>{
           {"every_step", Rule::kEveryStep}, {"window_mean", Rule::kWindowMean}})
    EXPECT_EQ(fromJson<core::GraspStabilityConfig>(json{{"rule", name}}).rule, value);
}

TEST(PlannerConfigJson, UnknownEnumNamesListTheAllowedOnes) {
  EXPECT_EQ(loadError<core::InformationGainConfig>(json{{"pixel_step_rule", "FixedRange"}}),
            "InformationGainConfig.pixel_step_rule: unknown value \"FixedRange\" (one of: "
            "fixed_range, per_view)");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"ig", {{"pixel_step_rule", "auto"}}}}),
            "ActPerMoMaConfig.ig.pixel_step_rule: unknown value \"auto\" (one of: fixed_range, "
            "per_view)");
  EXPECT_EQ(loadError<core::GridAStarConfig>(json{{"heuristic", "manhattan"}}),
            "GridAStarConfig.heuristic: unknown value \"manhattan\" (one of: euclidean, octile)");
  EXPECT_EQ(loadError<core::BreyerPolicyConfig>(json{{"astar", {{"heuristic", 1}}}}),
            "BreyerPolicyConfig.astar.heuristic: expected a string (one of: euclidean, octile)");
  EXPECT_EQ(loadError<core::ActPerMoMaConfig>(json{{"views", {{"sampling", "every_cell"}}}}),
            "ActPerMoMaConfig.views.sampling: unknown value \"every_cell\" (one of: every_k_cells, "
            "every_distance, every_azimuth_step)");
  EXPECT_EQ(
      loadError<core::NaivePolicyConfig>(json{{"perception", {{"stability", {{"rule", "mean"}}}}}}),
      "NaivePolicyConfig.perception.stability.rule: unknown value \"mean\" (one of: "
      "every_step, window_mean)");
}

TEST(PlannerConfigJson, NestedPartialKeepsTheEnclosingDefaults) {
  // ActPerMoMaConfig's ig defaults to PerView (InformationGainConfig's own default: FixedRange);
  // giving another ig field must not reset it.
  const auto c = fromJson<core::ActPerMoMaConfig>(json{{"ig", {{"march_step_voxels", 1.0}}}});
  EXPECT_EQ(c.ig.pixel_step_rule, core::PixelStepRule::PerView);
  EXPECT_DOUBLE_EQ(c.ig.march_step_voxels, 1.0);
  core::ActPerMoMaConfig want;
  want.ig.march_step_voxels = 1.0;
  EXPECT_EQ(c, want);
  const auto p = fromJson<core::PerceptionConfig>(json{{"navigation", {{"cell_m", 0.1}}}});
  core::PerceptionConfig pw;
  pw.navigation.cell_m = 0.1;
  EXPECT_EQ(p, pw);
}

TEST(PlannerConfigJson, EmbeddedReadKeepsOutAndIsAtomic) {
  core::ActPerMoMaConfig c;
  c.max_views = 12;
  fromJson(json{{"ig_weight", 0.4}}, c, "experiment.planner");
  EXPECT_EQ(c.max_views, 12);  // kept: not in the JSON
  EXPECT_DOUBLE_EQ(c.ig_weight, 0.4);
  const core::ActPerMoMaConfig before = c;
  EXPECT_EQ(errorOf([&] {
              fromJson(json{{"ig_weight", 0.9}, {"max_views", 0}}, c, "experiment.planner");
            }),
            "experiment.planner.max_views: out of range");
  EXPECT_EQ(c, before);  // untouched by the failed read
  core::NavigationMapConfig n;
  EXPECT_EQ(errorOf([&] {
              fromJson(json{{"cell_m", "small"}}, n, "demo.navigation");
            }),
            "demo.navigation.cell_m: expected a number");
  fromJson(json{{"surface_fill_max_gap_m", 0.1}}, n, "demo.navigation");
  EXPECT_DOUBLE_EQ(n.surface_fill_max_gap_m, 0.1);
  core::TsdfVolumeConfig t;
  fromJson(json{{"resolution", 32}}, t, "demo.tsdf");
  EXPECT_EQ(t.resolution, 32);
}

TEST(PlannerConfigJson, FullConfigThroughAFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("apm_test_planner_config_" + std::to_string(::getpid()) + ".json")).string();
  const core::ActPerMoMaConfig c = changedActPerMoMa();
  writeJsonFile(path, toJson(c));
  EXPECT_EQ(fromJson<core::ActPerMoMaConfig>(readJsonFile(path)), c);
  writeJsonFile(path, toJson(core::ActPerMoMaConfig{}));
  EXPECT_EQ(fromJson<core::ActPerMoMaConfig>(readJsonFile(path)), core::ActPerMoMaConfig{});
  std::filesystem::remove(path);
}

// docs/examples/actpermoma_config.json is the full default ActPerMoMaConfig as toJson writes it:
// a default changed in core, or a field added, fails here until the example is regenerated.
TEST(PlannerConfigJson, CheckedInExampleIsTheDefaults) {
  const std::string path =
      std::string(APM_SOURCE_DIR) + "/docs/examples/actpermoma_config.json";
  const json j = readJsonFile(path);
  EXPECT_EQ(fromJson<core::ActPerMoMaConfig>(j), core::ActPerMoMaConfig{});
  EXPECT_EQ(j, toJson(core::ActPerMoMaConfig{}));  // every field present, none extra
}

}  // namespace
}  // namespace apm::io
