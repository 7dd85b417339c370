#pragma once
// What the scene generator draws from. The defaults follow the authors' scene set-up
// (actpermoma/tasks/utils/scene_utils.py in their repository):
// a 0.77 m x 0.55 m table 0.50 m high, YCB objects upright with a random yaw, standing apart by
// their table-aligned boxes, the target the farthest of all but the last two objects.
// flatStressSceneConfig() keeps the earlier, denser scenes (objects lying on a taller table).
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apm/sim/scene.hpp"

namespace apm::sim {

// How far apart a newly placed object must stand from those already on the table.
enum class ObjectSpacing {
  TableAabb,    // its box aligned to the table's axes must not touch theirs: the reference's
                // check, which places objects on an unrotated table and turns the table after
  WorldAabb,    // the same with world axis-aligned boxes (sparser when the table is turned)
  NoCollision,  // only the shapes themselves must not intersect (denser clutter)
};
// "table_aabb", "world_aabb", "no_collision".
[[nodiscard]] const char* objectSpacingName(ObjectSpacing spacing);

struct SceneGenConfig {
  SceneKind kind = SceneKind::Simple;
  std::uint64_t seed = 0;

  // Table: centre at table_distance_m from the robot start (the origin, facing the table) at a
  // bearing uniform in [-pi, pi); the table's x axis points along that bearing, away from the
  // robot. The reference turns its table by a yaw independent of the bearing, so the robot's line
  // of sight crosses a long side in 61 % of its scenes: we let the long (0.77 m) side face the
  // robot, which makes x the 0.55 m depth.
  double table_distance_m = 2.0;
  double table_height_min_m = 0.50;  // top surface height, uniform in [min, max]
  double table_height_max_m = 0.50;
  Eigen::Vector2d table_top_size_m{0.55, 0.77};  // x (depth, along the bearing), y (across)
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
  double lying_probability = 0.0;   // chance of a non-upright resting orientation, if any
  ObjectSpacing object_spacing = ObjectSpacing::TableAabb;
  double rest_gap_m = 1e-4;         // objects' lowest point this far above the top (no contact)
  double table_edge_margin_m = 0.01;
  int max_object_attempts = 500;    // rejection-sampling draws per object
  int max_scene_attempts = 50;      // restarts of the object placement

  // Target: the object farthest in xy from the robot start (the reference's world origin, where
  // its robot starts) by its bounds centre, among those the catalogue allows and not among the
  // last target_excluded_last_n of the list (the reference excludes the last two).
  int target_excluded_last_n = 2;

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

  // complex_occluded (our own construction): the target's bounds centre within hard_far_band_m of the
  // square's far edge (and |y| <= hard_lateral_fraction * square / 2 in the table frame); one of
  // the two tallest other objects stands upright on the robot-start -> target line (xy, within
  // hard_occluder_jitter_m) between the min and max gap nearer; objects taller than the target
  // and other possible targets stay nearer.
  double hard_far_band_m = 0.06;
  double hard_lateral_fraction = 0.5;
  double hard_occluder_jitter_m = 0.01;
  double hard_occluder_min_gap_m = 0.08;
  double hard_occluder_max_gap_m = 0.22;

  // Rough target box: the target's true bounds grown by rough_target_margin_xy_m per side in x
  // and y and by rough_target_margin_top_m at the top; its bottom is the target's. The reference
  // hands its planner this box (information gain) and, separately, a goal position: the target's
  // centre shifted uniformly by up to rough_target_offset_m in x and y, on which it centres the
  // TSDF and the base goals. Our planner takes the box alone and centres all of them on it, so the
  // whole box is shifted by that offset: the TSDF lands where the reference's does, and the box,
  // with offset <= margin, still contains the target.
  double rough_target_margin_xy_m = 0.04;
  double rough_target_margin_top_m = 0.10;
  double rough_target_offset_m = 0.04;

  // Empty string when usable, otherwise what is wrong (fields named).
  [[nodiscard]] std::string validate() const;
};

// The generator's earlier scenes, a stress test for perception and grasping: a 0.8 m x 0.8 m
// table 0.70-0.80 m high, half the objects lying on a side, packed as tightly as their shapes
// allow, any object the catalogue allows may be the target, and a 5 cm rough box shifted by up
// to 2 cm.
SceneGenConfig flatStressSceneConfig(SceneKind kind = SceneKind::Simple, std::uint64_t seed = 0);

}  // namespace apm::sim
