#include "apm/core/naive_policy.hpp"

#include <cmath>

#include "apm/core/momentum.hpp"

namespace apm::core {

NaivePolicy::NaivePolicy(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector,
                         const Config& config)
    : config_(config),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar) {}

void NaivePolicy::reset() {
  perception_.reset();
}

void NaivePolicy::forgetTarget() {
  perception_.resetTarget();
}

Decision NaivePolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = StepClock::now();
  const StepStart start = beginStep(perception_, obs, snap);
  snap.mode = GoalMode::Grasp;
  const Eigen::Vector3d& target_W = start.target_W;
  const Eigen::Vector2d& target_xy = start.target_xy;
  const Eigen::Vector2d& robot_xy = start.robot_xy;
  const GraspDetection& det = start.detection;

  // Within reach of the target: grasp the best grasp, or give up at once (reference).
  if ((target_xy - robot_xy).norm() <= config_.grasp_radius_m) {
    const Decision d = det.stable_grasps.empty()
                           ? abortDecision(AbortReason::NoGraspInReach, obs.base, target_W)
                           : graspBestStableHere(det, robot_xy, target_W);
    snap.decision = d;
    snap.timings.total_ms = msSince(t_step);
    return d;
  }

  // The goal straight toward the robot first, then the ring (nearest azimuth first).
  auto t0 = StepClock::now();
  const OccupancyGrid grid = perception_.navigationMap().grid();
  BaseGoalConfig gc = config_.goals;
  gc.grasp_radius_m = config_.approach_radius_m;
  gc.first_azimuth_rad = azimuthAround(robot_xy, target_xy);
  const std::vector<BaseGoal> goals = sampleBaseGoals(target_xy, GoalMode::Grasp, grid, gc);
  snap.timings.goals_ms = msSince(t0);
  t0 = StepClock::now();
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, robot_xy, snap.goals);
  int chosen_goal = -1;
  double best_turn = 1e9;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    if (!planned.results[g].solved()) continue;
    const double turn = std::abs(wrapAngle(goals[g].azimuth_rad - gc.first_azimuth_rad));
    if (turn < best_turn - 1e-12) {
      best_turn = turn;
      chosen_goal = static_cast<int>(g);
    }
  }
  const std::vector<std::size_t> path_goal =
      snapshotSolvedPaths(planned, robot_xy, target_xy, snap.paths);
  for (std::size_t p = 0; p < path_goal.size(); ++p)
    if (static_cast<int>(path_goal[p]) == chosen_goal) snap.chosen_path = static_cast<int>(p);
  snap.timings.astar_ms = msSince(t0);

  Decision d;
  if (chosen_goal < 0)
    d = abortDecision(AbortReason::NoPath, obs.base, target_W);
  else if (perception_.viewsIntegrated() >= config_.max_views)
    d = abortDecision(AbortReason::ViewBudget, obs.base, target_W);
  else
    d = moveAlong(planned.results[static_cast<std::size_t>(chosen_goal)].path, obs.base, target_W,
                  config_.motion);
  snap.decision = d;
  snap.timings.total_ms = msSince(t_step);
  return d;
}

}  // namespace apm::core
