#pragma once
// Small pieces the policies share: stage timing, the opening of a step, facing the target, the
// move along a path, the A* stage over candidate goals, and grasping helpers.
#include <chrono>
#include <vector>

#include <Eigen/Core>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/decision.hpp"
#include "apm/core/grid_path.hpp"
#include "apm/core/observation.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/step_snapshot.hpp"

namespace apm::core {

using StepClock = std::chrono::steady_clock;
[[nodiscard]] double msSince(StepClock::time_point t0);

// What every policy's step starts with: a fresh snapshot (step index = views integrated before
// this one, poses), the view integrated and the grasps detected (with stability), both timed.
struct StepStart {
  Eigen::Vector3d target_W;
  Eigen::Vector2d target_xy;
  Eigen::Vector2d robot_xy;
  GraspDetection detection;
};
[[nodiscard]] StepStart beginStep(Perception& perception, const Observation& obs,
                                  StepSnapshot& snap);

// Grasp decision for the best stable grasp (detection must have one), executed where the robot
// stands, facing the target.
[[nodiscard]] Decision graspBestStableHere(const GraspDetection& detection,
                                           const Eigen::Vector2d& robot_xy,
                                           const Eigen::Vector3d& target_W);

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

// Snapshot entries for the solved paths, in goal order (appended to `out`); returns the goal
// index of each entry.
std::vector<std::size_t> snapshotSolvedPaths(const GoalPaths& planned,
                                             const Eigen::Vector2d& robot_xy,
                                             const Eigen::Vector2d& target_xy,
                                             std::vector<SnapshotPath>& out);
// Snapshot entries for this step's detections.
[[nodiscard]] std::vector<SnapshotGrasp> snapshotGrasps(const std::vector<Grasp>& detected,
                                                        const std::vector<bool>& stable);

}  // namespace apm::core
