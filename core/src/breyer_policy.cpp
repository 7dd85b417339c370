#include "apm/core/breyer_policy.hpp"


#include "apm/core/momentum.hpp"

namespace apm::core {

BreyerPolicy::BreyerPolicy(const Aabb& rough_target_W,
                           std::shared_ptr<const ReachabilitySource> reach,
                           std::shared_ptr<const GraspDetector> detector, const Config& config)
    : config_(config),
      reach_(std::move(reach)),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar) {}

void BreyerPolicy::reset() {
  perception_.reset();
}

void BreyerPolicy::forgetTarget() {
  perception_.resetTarget();
}

Decision BreyerPolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = StepClock::now();
  const StepStart start = beginStep(perception_, obs, snap);
  const Eigen::Vector3d& target_W = start.target_W;
  const Eigen::Vector2d& target_xy = start.target_xy;
  const Eigen::Vector2d& robot_xy = start.robot_xy;
  const GraspDetection& det = start.detection;

  const bool have_grasp = !det.stable_grasps.empty();
  snap.mode = have_grasp ? GoalMode::Grasp : GoalMode::Explore;

  // Grasp from here if reachable.
  auto t0 = StepClock::now();
  int grasp_here = -1;
  double yaw_here = facingYaw(robot_xy, target_xy);
  if (have_grasp && reach_) {
    double best = 0.0;
    for (std::size_t g = 0; g < det.stable_grasps.size(); ++g) {
      const ReachQuery q =
          bestReach(*reach_, det.stable_grasps[g].T_W_G, robot_xy, target_xy, config_.reach);
      if (q.score > best) {
        best = q.score;
        grasp_here = static_cast<int>(g);
        yaw_here = q.yaw_rad;
      }
    }
  } else if (have_grasp && (target_xy - robot_xy).norm() <= config_.fallback_grasp_radius_m) {
    grasp_here = 0;
  }
  snap.timings.reach_ms = msSince(t0);
  if (grasp_here >= 0) {
    Decision d;
    d.kind = DecisionKind::Grasp;
    d.grasp = det.stable_grasps[static_cast<std::size_t>(grasp_here)];
    d.grasp_index = det.stable_to_detected[static_cast<std::size_t>(grasp_here)];
    d.next_base_W = Pose2{robot_xy.x(), robot_xy.y(), yaw_here};
    d.look_at_W = target_W;
    snap.decision = d;
    snap.timings.total_ms = msSince(t_step);
    return d;
  }

  t0 = StepClock::now();
  const OccupancyGrid grid = perception_.navigationMap().grid();
  const std::vector<BaseGoal> goals = sampleBaseGoals(target_xy, snap.mode, grid, config_.goals);
  snap.timings.goals_ms = msSince(t0);
  t0 = StepClock::now();
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, robot_xy, snap.goals);
  const std::vector<std::size_t> path_goal =
      snapshotSolvedPaths(planned, robot_xy, target_xy, snap.paths);
  snap.timings.astar_ms = msSince(t0);

  // Score each reachable goal: its single view's IG (NBV), or the best R once a grasp exists.
  t0 = StepClock::now();
  double best_score = -1.0;
  if (!snap.paths.empty()) {
    const RearSideInformationGain ig(perception_.tsdf(), perception_.roughTarget_W(), config_.ig);
    for (std::size_t p = 0; p < snap.paths.size(); ++p) {
      SnapshotPath& sp = snap.paths[p];
      const BaseGoal& goal = goals[path_goal[p]];
      if (have_grasp && reach_) {
        const ExecUtility e = pathExecutionUtility(*reach_, det.stable_grasps,
                                                   goal.pose_W.position(), target_xy, 1.0,
                                                   PathUtilityConfig{false, 0.3, true,
                                                                     config_.reach.reach_yaw_count,
                                                                     config_.reach.reach_yaw_span_rad});
        sp.j_exec = sp.utility = e.j_exec;
        sp.best_reach = e.best_reach;
        if (e.best_grasp >= 0)
          sp.best_grasp_index = det.stable_to_detected[static_cast<std::size_t>(e.best_grasp)];
      } else {
        // The views at the goal cell only (a one-cell path), the better height kept.
        const GridPath at_goal = makeGridPath({goal.cell}, grid);
        for (const PathView& v : viewsAlongPath(at_goal, target_W, config_.views)) {
          const auto gain = static_cast<double>(ig.gain(v.T_W_C, obs.intrinsics));
          sp.views.push_back({v.T_W_C, gain, 0.0, v.position_index});
          sp.j_ig = std::max(sp.j_ig, gain);
        }
        sp.utility = sp.j_ig;
      }
      if (sp.utility > best_score) {
        best_score = sp.utility;
        snap.chosen_path = static_cast<int>(p);
      }
    }
  }
  snap.timings.ig_ms = msSince(t0);

  Decision d;
  if (snap.chosen_path < 0)
    d = abortDecision(AbortReason::NoPath, obs.base, target_W);
  else if (perception_.viewsIntegrated() >= config_.max_views)
    d = abortDecision(AbortReason::ViewBudget, obs.base, target_W);
  else
    d = moveAlong(planned.results[path_goal[static_cast<std::size_t>(snap.chosen_path)]].path,
                  obs.base, target_W, config_.motion);
  snap.decision = d;
  snap.timings.total_ms = msSince(t_step);
  return d;
}

}  // namespace apm::core
