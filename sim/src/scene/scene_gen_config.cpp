#include "apm/sim/scene_gen_config.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace apm::sim {

const char* objectSpacingName(ObjectSpacing spacing) {
  switch (spacing) {
    case ObjectSpacing::TableAabb: return "table_aabb";
    case ObjectSpacing::WorldAabb: return "world_aabb";
    case ObjectSpacing::NoCollision: return "no_collision";
  }
  return "unknown";
}

std::string SceneGenConfig::validate() const {
  std::ostringstream err;
  auto pos = [&](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0.0)) err << name << " must be positive; ";
  };
  auto nonNegative = [&](double v, const char* name) {
    if (!(v >= 0.0)) err << name << " must be >= 0; ";
  };
  auto range = [&](double lo, double hi, const char* name) {
    if (!(lo <= hi)) err << name << ": min must not exceed max; ";
  };
  pos(table_distance_m, "table_distance_m");
  pos(table_height_min_m, "table_height_min_m");
  pos(table_height_max_m, "table_height_max_m");
  range(table_height_min_m, table_height_max_m, "table_height");
  if (!table_top_size_m.allFinite() || !(table_top_size_m.array() > 0.0).all())
    err << "table_top_size_m must be positive; ";
  pos(table_thickness_m, "table_thickness_m");
  if (!(table_thickness_m < table_height_min_m)) err << "table_thickness_m must be below the table height; ";
  pos(table_leg_size_m, "table_leg_size_m");
  pos(floor_size_m, "floor_size_m");
  pos(simple_square_m, "simple_square_m");
  pos(complex_square_m, "complex_square_m");
  if (!(lying_probability >= 0.0 && lying_probability <= 1.0)) err << "lying_probability must be in [0, 1]; ";
  if (object_spacing != ObjectSpacing::WorldAabb && object_spacing != ObjectSpacing::TableAabb &&
      object_spacing != ObjectSpacing::NoCollision)
    err << "object_spacing is not a known rule; ";
  pos(rest_gap_m, "rest_gap_m");
  nonNegative(table_edge_margin_m, "table_edge_margin_m");
  if (max_object_attempts < 1) err << "max_object_attempts must be >= 1; ";
  if (max_scene_attempts < 1) err << "max_scene_attempts must be >= 1; ";
  if (max_obstacle_attempts < 1) err << "max_obstacle_attempts must be >= 1; ";
  if (target_excluded_last_n < 0) err << "target_excluded_last_n must be >= 0; ";
  pos(obstacle_side_min_m, "obstacle_side_min_m");
  range(obstacle_side_min_m, obstacle_side_max_m, "obstacle_side");
  pos(obstacle_height_min_m, "obstacle_height_min_m");
  range(obstacle_height_min_m, obstacle_height_max_m, "obstacle_height");
  if (!(obstacle_max_bearing_offset_rad >= 0.0 && obstacle_max_bearing_offset_rad <= std::numbers::pi))
    err << "obstacle_max_bearing_offset_rad must be in [0, pi]; ";
  pos(robot_footprint_radius_m, "robot_footprint_radius_m");
  nonNegative(obstacle_robot_clearance_m, "obstacle_robot_clearance_m");
  nonNegative(obstacle_table_clearance_m, "obstacle_table_clearance_m");
  nonNegative(table_approach_offset_m, "table_approach_offset_m");
  if (min_free_table_sides < 0 || min_free_table_sides > 4) err << "min_free_table_sides must be in [0, 4]; ";
  pos(hard_far_band_m, "hard_far_band_m");
  if (!(hard_lateral_fraction >= 0.0 && hard_lateral_fraction <= 1.0)) err << "hard_lateral_fraction must be in [0, 1]; ";
  nonNegative(hard_occluder_jitter_m, "hard_occluder_jitter_m");
  pos(hard_occluder_min_gap_m, "hard_occluder_min_gap_m");
  range(hard_occluder_min_gap_m, hard_occluder_max_gap_m, "hard_occluder_gap");
  nonNegative(rough_target_margin_xy_m, "rough_target_margin_xy_m");
  nonNegative(rough_target_margin_top_m, "rough_target_margin_top_m");
  if (!(rough_target_offset_m >= 0.0 && rough_target_offset_m <= rough_target_margin_xy_m))
    err << "rough_target_offset_m must be in [0, rough_target_margin_xy_m]; ";
  const auto& ids = kind == SceneKind::Simple ? simple_object_ids : complex_object_ids;
  if (ids.empty()) err << (kind == SceneKind::Simple ? "simple" : "complex") << "_object_ids must not be empty; ";
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j)
      if (ids[i] == ids[j]) err << "object id '" << ids[i] << "' listed twice; ";
  return err.str();
}

SceneGenConfig flatStressSceneConfig(SceneKind kind, std::uint64_t seed) {
  SceneGenConfig c;
  c.kind = kind;
  c.seed = seed;
  c.table_height_min_m = 0.70;
  c.table_height_max_m = 0.80;
  c.table_top_size_m = {0.8, 0.8};
  c.lying_probability = 0.5;
  c.object_spacing = ObjectSpacing::NoCollision;
  c.target_excluded_last_n = 0;
  c.rough_target_margin_xy_m = 0.05;
  c.rough_target_margin_top_m = 0.05;
  c.rough_target_offset_m = 0.02;
  return c;
}

}  // namespace apm::sim
