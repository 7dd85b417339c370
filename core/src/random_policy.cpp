#include "apm/core/random_policy.hpp"

#include <chrono>

#include "apm/core/momentum.hpp"

namespace apm::core {
namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

RandomPolicy::RandomPolicy(const Aabb& rough_target_W,
                           std::shared_ptr<const GraspDetector> detector, const Config& config)
    : config_(config),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar),
      rng_(config.seed) {}

void RandomPolicy::reset() {
  perception_.reset();
  rng_ = Rng(config_.seed);
  step_index_ = 0;
  views_used_ = 0;
}

Decision RandomPolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = Clock::now();
  snap = StepSnapshot{};
  snap.step_index = step_index_++;
  snap.base_W = obs.base;
  snap.T_W_C = obs.T_W_C;
  const Eigen::Vector3d target_W = perception_.targetCentre_W();
  const Eigen::Vector2d target_xy = target_W.head<2>();
  const Eigen::Vector2d robot_xy = obs.base.position();

  snap.timings.integrate_ms = perception_.integrate(obs);
  ++views_used_;
  const GraspDetection det = perception_.detect();
  snap.timings.detect_ms = det.time_ms;
  snap.grasps = snapshotGrasps(det.detected, det.stable);
  snap.mode = det.stable_grasps.empty() ? GoalMode::Explore : GoalMode::Grasp;

  if (!det.stable_grasps.empty() && (target_xy - robot_xy).norm() <= config_.grasp_radius_m) {
    Decision d;
    d.kind = DecisionKind::Grasp;
    d.grasp = det.stable_grasps.front();
    d.grasp_index = det.stable_to_detected.front();
    d.next_base_W = Pose2{robot_xy.x(), robot_xy.y(), facingYaw(robot_xy, target_xy)};
    d.look_at_W = target_W;
    snap.decision = d;
    snap.timings.total_ms = msSince(t_step);
    return d;
  }

  auto t0 = Clock::now();
  const OccupancyGrid grid = perception_.navigationMap().grid();
  const std::vector<BaseGoal> goals = sampleBaseGoals(target_xy, snap.mode, grid, config_.goals);
  snap.timings.goals_ms = msSince(t0);
  t0 = Clock::now();
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, robot_xy, snap.goals);
  std::vector<std::size_t> solved;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    if (!planned.results[g].solved()) continue;
    solved.push_back(g);
    SnapshotPath p;
    p.goal_index = static_cast<int>(g);
    p.points_W = planned.results[g].path.points_W;
    p.length_m = planned.results[g].path.length_m();
    p.turn_direction = turnDirection(p.points_W, robot_xy, target_xy);
    snap.paths.push_back(std::move(p));
  }
  snap.timings.astar_ms = msSince(t0);

  Decision d;
  if (solved.empty()) {
    d = abortDecision(AbortReason::NoPath, obs.base, target_W);
  } else if (views_used_ >= config_.max_views) {
    d = abortDecision(AbortReason::ViewBudget, obs.base, target_W);
  } else {
    snap.chosen_path =
        static_cast<int>(rng_.uniformInt(0, static_cast<std::int64_t>(solved.size()) - 1));
    d = moveAlong(planned.results[solved[static_cast<std::size_t>(snap.chosen_path)]].path,
                  obs.base, target_W, config_.motion);
  }
  snap.decision = d;
  snap.timings.total_ms = msSince(t_step);
  return d;
}

}  // namespace apm::core
