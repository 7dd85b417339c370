#include "apm/core/policy_steps.hpp"

#include <chrono>
#include <cmath>

#include "apm/core/momentum.hpp"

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
    case AbortReason::NoGraspInReach: return "NoGraspInReach";
    case AbortReason::LowInformationGain: return "LowInformationGain";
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

std::vector<std::size_t> snapshotSolvedPaths(const GoalPaths& planned,
                                             const Eigen::Vector2d& robot_xy,
                                             const Eigen::Vector2d& target_xy,
                                             std::vector<SnapshotPath>& out) {
  std::vector<std::size_t> goal_of_path;
  for (std::size_t g = 0; g < planned.results.size(); ++g) {
    const PathResult& r = planned.results[g];
    if (!r.solved()) continue;
    SnapshotPath p;
    p.goal_index = static_cast<int>(g);
    p.points_W = r.path.points_W;
    p.length_m = r.path.length_m();
    p.turn_direction = turnDirection(p.points_W, robot_xy, target_xy);
    out.push_back(std::move(p));
    goal_of_path.push_back(g);
  }
  return goal_of_path;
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

double msSince(StepClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(StepClock::now() - t0).count();
}

StepStart beginStep(Perception& perception, const Observation& obs, StepSnapshot& snap) {
  snap = StepSnapshot{};
  snap.step_index = perception.viewsIntegrated();
  snap.base_W = obs.base;
  snap.T_W_C = obs.T_W_C;
  StepStart s;
  s.target_W = perception.targetCentre_W();
  s.target_xy = s.target_W.head<2>();
  s.robot_xy = obs.base.position();
  snap.timings.integrate_ms = perception.integrate(obs);
  s.detection = perception.detect();
  snap.timings.detect_ms = s.detection.time_ms;
  snap.grasps = snapshotGrasps(s.detection.detected, s.detection.stable);
  return s;
}

Decision graspBestStableHere(const GraspDetection& detection, const Eigen::Vector2d& robot_xy,
                             const Eigen::Vector3d& target_W) {
  Decision d;
  d.kind = DecisionKind::Grasp;
  d.grasp = detection.stable_grasps.front();  // best quality first
  d.grasp_index = detection.stable_to_detected.front();
  d.next_base_W = Pose2{robot_xy.x(), robot_xy.y(), facingYaw(robot_xy, target_W.head<2>())};
  d.look_at_W = target_W;
  return d;
}

}  // namespace apm::core
