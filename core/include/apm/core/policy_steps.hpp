#pragma once
// Small pieces the policies share: facing the target, the move along a path, the A* stage over
// candidate goals, and grasping helpers.
#include <vector>

#include <Eigen/Core>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/decision.hpp"
#include "apm/core/grid_path.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/step_snapshot.hpp"

namespace apm::core {

struct BaseMotionConfig {
  double max_step_m = 0.3;   // reference: at most 0.3 m per step
  int lookahead_cells = 5;   // reference: head for the cell ~5 cells ahead
  bool operator==(const BaseMotionConfig&) const = default;
};

// Yaw at `from_xy` facing `target_xy`.
[[nodiscard]] double facingYaw(const Eigen::Vector2d& from_xy, const Eigen::Vector2d& target_xy);

// Move decision: the first step along `path` from the robot, the base facing the target there.
[[nodiscard]] Decision moveAlong(const GridPath& path, const Pose2& base_W,
                                 const Eigen::Vector3d& target_W, const BaseMotionConfig& motion);

// A* from the robot to every feasible goal (infeasible ones are not planned: NoPath). The
// snapshot's goals are filled; returns one result per goal.
[[nodiscard]] GoalPaths planToFeasibleGoals(GridAStar& astar, const OccupancyGrid& observed,
                                            const std::vector<BaseGoal>& goals,
                                            const Eigen::Vector2d& robot_W,
                                            std::vector<SnapshotGoal>& snapshot_goals);

// Snapshot entries for this step's detections.
[[nodiscard]] std::vector<SnapshotGrasp> snapshotGrasps(const std::vector<Grasp>& detected,
                                                        const std::vector<bool>& stable);

}  // namespace apm::core
