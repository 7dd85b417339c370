#include "apm/core/random_policy.hpp"

#include <stdexcept>

#include "apm/core/momentum.hpp"

namespace apm::core {

std::string RandomPolicyConfig::validate() const {
  std::string err;
  if (auto e = perception.validate(); !e.empty()) err += "perception: " + e;
  if (auto e = goals.validate(); !e.empty()) err += "goals: " + e + " ";
  if (auto e = astar.validate(); !e.empty()) err += "astar: " + e + " ";
  if (!(motion.max_step_m > 0.0)) err += "motion.max_step_m ";
  if (!(grasp_radius_m >= 0.0)) err += "grasp_radius_m ";
  if (!(grasp_mode_min_coverage_rad >= 0.0)) err += "grasp_mode_min_coverage_rad ";
  if (max_views < 1) err += "max_views ";
  return err;
}

RandomPolicy::RandomPolicy(const Aabb& rough_target_W,
                           std::shared_ptr<const GraspDetector> detector, const Config& config)
    : config_(config),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar),
      rng_(config.seed) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("RandomPolicyConfig: " + err);
}

void RandomPolicy::reset() {
  perception_.reset();
  rng_ = Rng(config_.seed);
  coverage_.reset();
}

void RandomPolicy::forgetTarget() {
  perception_.resetTarget();
  coverage_.reset();
}

Decision RandomPolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = StepClock::now();
  const StepStart start = beginStep(perception_, obs, snap);
  const Eigen::Vector3d& target_W = start.target_W;
  const Eigen::Vector2d& target_xy = start.target_xy;
  const Eigen::Vector2d& robot_xy = start.robot_xy;
  const GraspDetection& det = start.detection;

  snap.covered_azimuth_rad =
      coverage_.add(azimuthAround(obs.T_W_C.translation().head<2>(), target_xy));
  snap.mode = !det.stable_grasps.empty() &&
                      snap.covered_azimuth_rad >= config_.grasp_mode_min_coverage_rad
                  ? GoalMode::Grasp
                  : GoalMode::Explore;

  if (snap.mode == GoalMode::Grasp && (target_xy - robot_xy).norm() <= config_.grasp_radius_m) {
    Decision d = graspBestStableHere(det, robot_xy, target_W);
    snap.decision = d;
    snap.timings.total_ms = msSince(t_step);
    return d;
  }

  auto t0 = StepClock::now();
  const OccupancyGrid grid = perception_.navigationMap().grid();
  const std::vector<BaseGoal> goals = sampleBaseGoals(target_xy, snap.mode, grid, config_.goals);
  snap.timings.goals_ms = msSince(t0);
  t0 = StepClock::now();
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, robot_xy, snap.goals);
  const std::vector<std::size_t> solved =
      snapshotSolvedPaths(planned, robot_xy, target_xy, snap.paths);
  snap.timings.astar_ms = msSince(t0);

  Decision d;
  if (solved.empty()) {
    d = abortDecision(AbortReason::NoPath, obs.base, target_W);
  } else if (perception_.viewsIntegrated() >= config_.max_views) {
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
