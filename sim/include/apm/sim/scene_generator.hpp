#pragma once
// Random scenes as in the paper: a table 2 m from the robot at a random bearing, YCB objects
// resting on it inside a square, a floor obstacle in complex scenes. Every draw comes from one
// core::Rng seeded with config.seed, so the same config gives the same scene bit for bit.
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "apm/sim/object_model.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace apm::sim {

struct SceneGenConfig {
  SceneKind kind = SceneKind::Simple;
  std::uint64_t seed = 0;

  // Table: centre at table_distance_m from the robot start (the origin, facing the table) at a
  // bearing uniform in [-pi, pi); the table's x axis points along that bearing.
  double table_distance_m = 2.0;
  double table_height_min_m = 0.7;  // top surface height, uniform in [min, max]
  double table_height_max_m = 0.8;
  Eigen::Vector2d table_top_size_m{0.8, 0.8};
  double table_thickness_m = 0.04;
  double table_leg_size_m = 0.05;
  double floor_size_m = 12.0;

  // Objects: each object's bounds centre (xy) uniform in a square centred on the table, aligned
  // with the table frame; the whole footprint stays table_edge_margin_m inside the top's edges.
  double simple_square_m = 0.25;
  double complex_square_m = 0.40;
  std::vector<std::string> simple_object_ids{"004_sugar_box", "008_pudding_box",
                                             "010_potted_meat_can", "061_foam_brick"};
  std::vector<std::string> complex_object_ids{"025_mug", "011_banana", "009_gelatin_box",
                                              "006_mustard_bottle", "003_cracker_box",
                                              "021_bleach_cleanser"};
  double lying_probability = 0.5;   // chance of a non-upright resting orientation, if any
  double rest_gap_m = 1e-4;         // objects' lowest point this far above the top (no contact)
  double table_edge_margin_m = 0.01;
  int max_object_attempts = 500;    // rejection-sampling draws per object
  int max_scene_attempts = 50;      // restarts of the object placement

  // Floor obstacle (complex kinds): a box with sides uniform in [side_min, side_max], height in
  // [height_min, height_max], random yaw; centre bearing within obstacle_max_bearing_offset_rad of
  // the table's bearing, nearer than the table centre.
  double obstacle_side_min_m = 0.3;
  double obstacle_side_max_m = 0.6;
  double obstacle_height_min_m = 0.4;
  double obstacle_height_max_m = 1.0;
  double obstacle_max_bearing_offset_rad = std::numbers::pi / 3.0;
  double robot_footprint_radius_m = 0.27;   // TIAGo++ base
  double obstacle_robot_clearance_m = 0.10; // beyond the footprint radius
  double obstacle_table_clearance_m = 0.10; // between obstacle and table footprints
  // Reachability: at least min_free_table_sides of the table's four side approach points (a
  // side's midpoint pushed table_approach_offset_m outwards) must be footprint radius +
  // obstacle_robot_clearance_m away from the obstacle (the rest of the floor is free, so the robot
  // can drive around the single box to them).
  double table_approach_offset_m = 0.35;
  int min_free_table_sides = 2;
  int max_obstacle_attempts = 1000;

  // complex_hard: the target's bounds centre within hard_far_band_m of the square's far edge (and
  // |y| <= hard_lateral_fraction * square / 2 in the table frame); the tallest other object stands
  // upright on the robot-start -> target line (xy, within hard_occluder_jitter_m) between 0.08 m
  // and 0.22 m nearer; objects taller than the target and possible targets stay nearer.
  double hard_far_band_m = 0.06;
  double hard_lateral_fraction = 0.5;
  double hard_occluder_jitter_m = 0.01;
  double hard_occluder_min_gap_m = 0.08;
  double hard_occluder_max_gap_m = 0.22;

  // Rough target box: the true bounds grown by rough_target_margin_m per side in x and y and at the
  // top (its bottom stays on the tabletop, where the TSDF is placed), its centre shifted in x and y
  // by up to rough_target_offset_m (< margin, so it still contains the target).
  double rough_target_margin_m = 0.05;
  double rough_target_offset_m = 0.02;

  // Empty string when usable, otherwise what is wrong (fields named).
  [[nodiscard]] std::string validate() const;
};

// Throws std::invalid_argument for a bad config or unknown ids, std::runtime_error (naming the
// object, kind and seed) if placement fails within the attempt budgets.
Scene generateScene(const SceneGenConfig& config, const ObjectCatalog& catalog = ycbCatalog());

// Distance in xy from the robot start to an object's bounds centre (the target rule's measure).
double distanceFromStartXY(const Scene& scene, std::size_t i,
                           const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
