#pragma once
// Everything one planning step saw and decided, as plain values (no pointers into the planner):
// the episode log, the WebSocket stream and the renderer read snapshots and nothing else.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/decision.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

struct SnapshotGoal {
  BaseGoal goal;                                // pose, azimuth, status against the grid
  PathStatus path_status = PathStatus::NoPath;  // A* outcome (NoPath when not planned)
};

struct SnapshotView {
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  double ig = 0.0;      // IG_rear (voxels)
  double dist_m = 0.0;  // eq. (2)'s dist (already clamped)
  int position_index = 0;  // views at one path position (different heights) share it
};

struct SnapshotPath {
  int goal_index = -1;                   // into StepSnapshot::goals
  std::vector<Eigen::Vector2d> points_W; // A* cell centres, robot first
  double length_m = 0.0;
  std::vector<SnapshotView> views;
  double j_ig = 0.0;     // eq. (2)
  double j_exec = 0.0;   // eq. (3); 0 while exploring
  double utility = 0.0;  // eq. (1): w_IG J_IG + w_exec J_exec (before momentum)
  int best_grasp_index = -1;  // into StepSnapshot::grasps; -1 when no grasp is reachable
  double best_reach = 0.0;    // R(g, goal) of that grasp, arm-agnostic (max over arms and yaws)
  int turn_direction = 0;     // +1 counter-clockwise around the target, -1 clockwise
};

struct SnapshotGrasp {
  Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
  double quality = 0.0;
  double width_m = 0.0;
  bool stable = false;
  double best_reach = 0.0;  // max over candidate goals of R(g, goal)
};

struct StageTimings {
  double integrate_ms = 0.0;
  double detect_ms = 0.0;
  double goals_ms = 0.0;
  double astar_ms = 0.0;
  double ig_ms = 0.0;
  double reach_ms = 0.0;       // J_exec, including exec_check_ms
  double exec_check_ms = 0.0;  // observed world for the arm and executability checks
  double total_ms = 0.0;
};

struct StepSnapshot {
  int step_index = 0;
  Pose2 base_W;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  GoalMode mode = GoalMode::Explore;
  double covered_azimuth_rad = 0.0;
  std::vector<SnapshotGoal> goals;
  std::vector<SnapshotPath> paths;  // solved paths only
  int chosen_path = -1;             // into paths; -1 when none
  std::vector<SnapshotGrasp> grasps;
  Decision decision;
  StageTimings timings;
};

}  // namespace apm::core
