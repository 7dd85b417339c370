#include "apm/core/policy_steps.hpp"

#include <cmath>

namespace apm::core {

const char* toString(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::Move: return "Move";
    case DecisionKind::Grasp: return "Grasp";
    case DecisionKind::Abort: return "Abort";
  }
  return "?";
}

const char* toString(AbortReason reason) {
  switch (reason) {
    case AbortReason::None: return "None";
    case AbortReason::ViewBudget: return "ViewBudget";
    case AbortReason::NoPath: return "NoPath";
  }
  return "?";
}

double facingYaw(const Eigen::Vector2d& from_xy, const Eigen::Vector2d& target_xy) {
  const Eigen::Vector2d d = target_xy - from_xy;
  return std::atan2(d.y(), d.x());
}

Decision moveAlong(const GridPath& path, const Pose2& base_W, const Eigen::Vector3d& target_W,
                   const BaseMotionConfig& motion) {
  Decision d;
  d.kind = DecisionKind::Move;
  const Eigen::Vector2d next =
      nextBaseStep_W(path, base_W.position(), motion.lookahead_cells, motion.max_step_m);
  d.next_base_W = Pose2{next.x(), next.y(), facingYaw(next, target_W.head<2>())};
  d.look_at_W = target_W;
  return d;
}

GoalPaths planToFeasibleGoals(GridAStar& astar, const OccupancyGrid& observed,
                              const std::vector<BaseGoal>& goals, const Eigen::Vector2d& robot_W,
                              std::vector<SnapshotGoal>& snapshot_goals) {
  astar.setGrid(observed);
  std::vector<Eigen::Vector2i> cells;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < goals.size(); ++i)
    if (goals[i].feasible()) {
      cells.push_back(goals[i].cell);
      which.push_back(i);
    }
  GoalPaths planned = astar.planToGoals(observed.worldToCell(robot_W), cells);
  GoalPaths all;
  all.start_cell = planned.start_cell;
  all.start_recovered = planned.start_recovered;
  all.budget_retried = planned.budget_retried;
  all.results.resize(goals.size());
  for (std::size_t k = 0; k < which.size(); ++k) all.results[which[k]] = std::move(planned.results[k]);
  snapshot_goals.clear();
  for (std::size_t i = 0; i < goals.size(); ++i)
    snapshot_goals.push_back({goals[i], all.results[i].status});
  return all;
}

std::vector<SnapshotGrasp> snapshotGrasps(const std::vector<Grasp>& detected,
                                          const std::vector<bool>& stable) {
  std::vector<SnapshotGrasp> out;
  out.reserve(detected.size());
  for (std::size_t i = 0; i < detected.size(); ++i)
    out.push_back({detected[i].T_W_G, detected[i].quality, detected[i].width_m,
                   i < stable.size() && stable[i], 0.0});
  return out;
}

}  // namespace apm::core
