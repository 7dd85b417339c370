#include "apm/core/actpermoma_policy.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <map>
#include <stdexcept>

namespace apm::core {
namespace {

bool anyReach(const std::vector<ExecUtility>& exec) {
  return std::any_of(exec.begin(), exec.end(), [](const ExecUtility& e) { return e.j_exec > 0.0; });
}

// Views along different paths through the same cell have bit-identical look-at poses, so the
// camera position (quantised to 1 um) identifies a view.
using ViewKey = std::array<std::int64_t, 3>;
ViewKey viewKey(const Eigen::Isometry3d& T_W_C) {
  const Eigen::Vector3d t = T_W_C.translation() * 1e6;
  return {std::llround(t.x()), std::llround(t.y()), std::llround(t.z())};
}

}  // namespace

std::string ActPerMoMaConfig::validate() const {
  std::string err;
  if (auto e = perception.validate(); !e.empty()) err += "perception: " + e;
  if (auto e = goals.validate(); !e.empty()) err += "goals: " + e + " ";
  if (auto e = astar.validate(); !e.empty()) err += "astar: " + e + " ";
  if (auto e = views.validate(); !e.empty()) err += "views: " + e + " ";
  if (auto e = ig.validate(); !e.empty()) err += "ig: " + e + " ";
  if (auto e = utility.validate(); !e.empty()) err += "utility: " + e + " ";
  if (auto e = momentum.validate(); !e.empty()) err += "momentum: " + e + " ";
  if (!(motion.max_step_m > 0.0)) err += "motion.max_step_m ";
  if (auto e = exec_check.validate(); !e.empty()) err += "exec_check: " + e;
  if (auto e = observed_world.validate(); !e.empty()) err += "observed_world: " + e;
  if (!(ig_weight >= 0.0)) err += "ig_weight ";
  if (!(exec_weight >= 0.0)) err += "exec_weight ";
  if (!(arm_activation_radius_m >= 0.0)) err += "arm_activation_radius_m ";
  if (max_views < 1) err += "max_views ";
  if (!(ig_only_grasp_radius_m >= 0.0)) err += "ig_only_grasp_radius_m ";
  return err;
}

ActPerMoMaPolicy::ActPerMoMaPolicy(const Aabb& rough_target_W,
                                   std::shared_ptr<const ReachabilitySource> reach,
                                   std::shared_ptr<const GraspDetector> detector,
                                   const Config& config,
                                   std::shared_ptr<const GraspExecutability> exec)
    : config_(config),
      reach_(std::move(reach)),
      exec_(std::move(exec)),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar),
      momentum_(config.momentum) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("ActPerMoMaConfig: " + err);
  if (config_.no_weights) config_.utility.distance_weighting = false;
}

std::string ActPerMoMaPolicy::name() const {
  if (config_.ig_only) return "ActPerMoMa-IG-only";
  if (config_.no_weights) return "ActPerMoMa-no-weights";
  return "ActPerMoMa";
}

void ActPerMoMaPolicy::reset() {
  perception_.reset();
  momentum_.reset();
  coverage_.reset();
}

void ActPerMoMaPolicy::forgetTarget() {
  perception_.resetTarget();
  coverage_.reset();
}

Decision ActPerMoMaPolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = StepClock::now();
  const StepStart start = beginStep(perception_, obs, snap);
  const Eigen::Vector3d& target_W = start.target_W;
  const Eigen::Vector2d& target_xy = start.target_xy;
  const Eigen::Vector2d& robot_xy = start.robot_xy;
  const GraspDetection& det = start.detection;
  snap.grasps = snapshotGrasps(det.detected, det.stable);

  // 1-2. Perception.
  snap.covered_azimuth_rad =
      coverage_.add(azimuthAround(obs.T_W_C.translation().head<2>(), target_xy));

  // 3. Mode and goals.
  auto t0 = StepClock::now();
  snap.mode = !det.stable_grasps.empty() &&
                      snap.covered_azimuth_rad >= config_.grasp_mode_min_coverage_rad
                  ? GoalMode::Grasp
                  : GoalMode::Explore;
  const OccupancyGrid grid = perception_.navigationMap().grid();
  const std::vector<BaseGoal> goals = sampleBaseGoals(target_xy, snap.mode, grid, config_.goals);
  snap.timings.goals_ms = msSince(t0);

  // 4. A*.
  t0 = StepClock::now();
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, robot_xy, snap.goals);
  const std::vector<std::size_t> path_goal =  // snapshot path -> goal index
      snapshotSolvedPaths(planned, robot_xy, target_xy, snap.paths);
  snap.timings.astar_ms = msSince(t0);

  // 5-6a. Views, IG (each distinct view once), J_IG.
  t0 = StepClock::now();
  if (!snap.paths.empty()) {
    const RearSideInformationGain ig(perception_.tsdf(), perception_.roughTarget_W(), config_.ig);
    std::vector<std::vector<PathView>> path_views(snap.paths.size());
    std::map<ViewKey, std::size_t> unique_index;
    std::vector<Eigen::Isometry3d> unique_poses;
    for (std::size_t p = 0; p < snap.paths.size(); ++p) {
      viewsAlongPath(planned.results[path_goal[p]].path, target_W, config_.views, path_views[p]);
      for (const PathView& v : path_views[p])
        if (unique_index.emplace(viewKey(v.T_W_C), unique_poses.size()).second)
          unique_poses.push_back(v.T_W_C);
    }
    const std::vector<std::int64_t> gains = ig.gains(unique_poses, obs.intrinsics);
    std::vector<ViewGain> vg;
    for (std::size_t p = 0; p < snap.paths.size(); ++p) {
      SnapshotPath& sp = snap.paths[p];
      vg.clear();
      for (const PathView& v : path_views[p]) {
        const double gain = static_cast<double>(gains[unique_index.at(viewKey(v.T_W_C))]);
        vg.push_back({gain, v.path_distance_m, v.position_index});
        sp.views.push_back({v.T_W_C, gain,
                            std::max(v.path_distance_m, config_.utility.min_distance_m),
                            v.position_index});
      }
      sp.j_ig = pathInformationUtility(vg, config_.utility);
    }
  }
  snap.timings.ig_ms = msSince(t0);

  // 6b. J_exec in grasp mode.
  t0 = StepClock::now();
  const bool use_exec = snap.mode == GoalMode::Grasp && !config_.ig_only && reach_ != nullptr;
  const bool check_exec = use_exec && exec_ != nullptr && config_.exec_check.enabled;
  ExecCheckStats exec_stats;
  ObservedWorld world;
  if (check_exec) {
    const auto t_world = StepClock::now();
    world = buildObservedWorld(perception_, config_.observed_world);
    exec_stats.check_ms += msSince(t_world);
  }
  // J_exec from `from_xy` over the stable grasps (executable ones only when checking).
  const auto execUtility = [&](const Eigen::Vector2d& from_xy, double length_m) {
    return check_exec ? executablePathUtility(*reach_, *exec_, world, det.stable_grasps, from_xy,
                                              target_xy, length_m, config_.utility,
                                              config_.exec_check, &exec_stats)
                      : pathExecutionUtility(*reach_, det.stable_grasps, from_xy, target_xy,
                                             length_m, config_.utility);
  };
  std::vector<ExecUtility> exec(snap.paths.size());
  if (use_exec) {
    for (std::size_t p = 0; p < snap.paths.size(); ++p) {
      SnapshotPath& sp = snap.paths[p];
      const BaseGoal& goal = goals[path_goal[p]];
      exec[p] = execUtility(goal.pose_W.position(), sp.length_m);
      sp.j_exec = exec[p].j_exec;
      sp.best_reach = exec[p].best_reach;
      if (exec[p].best_grasp >= 0) {
        sp.best_grasp_index = det.stable_to_detected[static_cast<std::size_t>(exec[p].best_grasp)];
        SnapshotGrasp& sg = snap.grasps[static_cast<std::size_t>(sp.best_grasp_index)];
        sg.best_reach = std::max(sg.best_reach, exec[p].best_reach);
      }
    }
  }
  snap.timings.reach_ms = msSince(t0);

  // 7. tau* with momentum.
  std::vector<MomentumCandidate> candidates;
  for (std::size_t p = 0; p < snap.paths.size(); ++p) {
    SnapshotPath& sp = snap.paths[p];
    sp.utility = config_.ig_weight * sp.j_ig + config_.exec_weight * sp.j_exec;
    const BaseGoal& goal = goals[path_goal[p]];
    candidates.push_back({goal.index, sp.utility, sp.turn_direction,
                          (goal.pose_W.position() - robot_xy).norm()});
  }
  const double momentum = snap.mode == GoalMode::Grasp ? config_.momentum.grasp_mode_momentum
                                                       : config_.momentum.explore_momentum;
  snap.chosen_path =
      momentum_.select(candidates, momentum, azimuthAround(robot_xy, target_xy));

  // 8. Decision.
  Decision d;
  if (snap.chosen_path < 0) {
    d = abortDecision(AbortReason::NoPath, obs.base, target_W);
  } else {
    const auto c = static_cast<std::size_t>(snap.chosen_path);
    const SnapshotPath& sp = snap.paths[c];
    const BaseGoal& goal = goals[path_goal[c]];
    bool grasp = false;
    ExecUtility here;  // the grasp's utility from where the robot stands
    const bool at_goal =
        (goal.pose_W.position() - robot_xy).norm() <= config_.arm_activation_radius_m;
    if (!config_.ig_only && config_.activate_on_any_reach) {
      // The authors': at tau*'s goal once any path reaches a grasp; tau*'s best-reach grasp,
      // else the best-quality one (their argmax over all-zero scores).
      grasp = use_exec && at_goal && anyReach(exec) && !det.stable_grasps.empty();
      here = exec[c];
      if (grasp) {
        const auto k = static_cast<std::size_t>(std::max(here.best_grasp, 0));
        d.grasp = det.stable_grasps[k];
        d.grasp_index = det.stable_to_detected[k];
      }
    } else if (!config_.ig_only) {
      grasp = use_exec && sp.best_grasp_index >= 0 && sp.j_exec > config_.exec_threshold && at_goal;
      // The goal's grasp, or (checking) the best grasp executable from where the robot stands.
      here = grasp && check_exec ? execUtility(robot_xy, 0.0) : exec[c];
      grasp = grasp && here.best_grasp >= 0;
      if (grasp) {
        d.grasp = det.stable_grasps[static_cast<std::size_t>(here.best_grasp)];
        d.grasp_index = det.stable_to_detected[static_cast<std::size_t>(here.best_grasp)];
      }
    } else if (snap.mode == GoalMode::Grasp &&
               (target_xy - robot_xy).norm() <= config_.ig_only_grasp_radius_m) {
      grasp = true;
      d.grasp = det.stable_grasps.front();  // best quality
      d.grasp_index = det.stable_to_detected.front();
    }
    if (grasp) {
      d.kind = DecisionKind::Grasp;
      d.look_at_W = target_W;
      // The arm is activated where the robot stands, at the yaw reaching best from there.
      double yaw = facingYaw(robot_xy, target_xy);
      if (check_exec) {
        yaw = here.base_yaw_rad;  // the yaw found executable
      } else if (reach_) {
        const ReachQuery q = bestReach(*reach_, d.grasp.T_W_G, robot_xy, target_xy, config_.utility);
        if (q.score > 0.0) yaw = q.yaw_rad;
      }
      d.next_base_W = Pose2{robot_xy.x(), robot_xy.y(), yaw};
    } else if (perception_.viewsIntegrated() >= config_.max_views) {
      d = abortDecision(AbortReason::ViewBudget, obs.base, target_W);
    } else {
      d = moveAlong(planned.results[path_goal[c]].path, obs.base, target_W, config_.motion);
    }
  }
  snap.decision = d;
  snap.timings.exec_check_ms = exec_stats.check_ms;
  snap.timings.total_ms = msSince(t_step);
  return d;
}

}  // namespace apm::core
