#include "apm/core/breyer_policy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "apm/core/look_at.hpp"

namespace apm::core {
namespace {

// One next-best-view candidate per goal azimuth: the better of its heights' views.
struct ViewCandidate {
  BaseGoal goal;                    // under the kept view
  std::vector<SnapshotView> views;  // every height's view at this azimuth
  double gain = -1.0;               // the kept view's IG
};

// The views on the sphere of radius_m around the box centre at each camera height (a height the
// sphere does not reach has no view), scored in one batch; the better height per azimuth kept
// (the first listed on a tie).
std::vector<ViewCandidate> sphereViewCandidates(const Perception& perception,
                                                const OccupancyGrid& grid, double radius_m,
                                                const BreyerPolicyConfig& config,
                                                const CameraIntrinsics& intrinsics) {
  const Eigen::Vector3d centre_W = perception.targetCentre_W();
  std::vector<ViewCandidate> out(static_cast<std::size_t>(config.goals.num_goals));
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::size_t> pose_azimuth;
  std::vector<BaseGoal> pose_goal;
  for (const double height_m : config.camera_heights_m) {
    const double dz = height_m - centre_W.z();
    if (!(radius_m > std::abs(dz))) continue;
    BaseGoalConfig at_height = config.goals;
    at_height.explore_radius_m = std::sqrt(radius_m * radius_m - dz * dz);
    for (const BaseGoal& g : sampleBaseGoals(centre_W.head<2>(), GoalMode::Explore, grid,
                                             at_height)) {
      const Eigen::Vector2d eye = g.pose_W.position();
      poses.push_back(lookAtCameraPose({eye.x(), eye.y(), height_m}, centre_W));
      pose_azimuth.push_back(static_cast<std::size_t>(g.index));
      pose_goal.push_back(g);
    }
  }
  const RearSideInformationGain ig(perception.tsdf(), perception.roughTarget_W(), config.ig);
  const std::vector<std::int64_t> gains = ig.gains(poses, intrinsics);
  for (std::size_t v = 0; v < poses.size(); ++v) {
    ViewCandidate& c = out[pose_azimuth[v]];
    const auto gain = static_cast<double>(gains[v]);
    c.views.push_back({poses[v], gain, 0.0, 0});
    if (gain > c.gain) {
      c.gain = gain;
      c.goal = pose_goal[v];
    }
  }
  std::erase_if(out, [](const ViewCandidate& c) { return c.views.empty(); });
  return out;
}

}  // namespace

std::string BreyerPolicyConfig::validate() const {
  std::string err;
  if (auto e = perception.validate(); !e.empty()) err += "perception: " + e;
  if (auto e = goals.validate(); !e.empty()) err += "goals: " + e + " ";
  if (auto e = astar.validate(); !e.empty()) err += "astar: " + e + " ";
  if (auto e = ig.validate(); !e.empty()) err += "ig: " + e + " ";
  if (!(motion.max_step_m > 0.0)) err += "motion.max_step_m ";
  if (camera_heights_m.empty()) err += "camera_heights_m ";
  for (const double h : camera_heights_m)
    if (!std::isfinite(h)) err += "camera_heights_m ";
  if (!(view_radius_m > 0.0)) err += "view_radius_m ";
  if (!(grasp_view_radius_m > 0.0)) err += "grasp_view_radius_m ";
  if (!(grasp_radius_m >= 0.0)) err += "grasp_radius_m ";
  if (!(min_gain >= 0.0)) err += "min_gain ";
  if (max_views < 1) err += "max_views ";
  return err;
}

BreyerPolicy::BreyerPolicy(const Aabb& rough_target_W,
                           std::shared_ptr<const GraspDetector> detector, const Config& config)
    : config_(config),
      perception_(rough_target_W, std::move(detector), config.perception),
      astar_(config.astar) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("BreyerPolicyConfig: " + err);
}

void BreyerPolicy::reset() {
  perception_.reset();
  grasp_mode_ = false;
}

void BreyerPolicy::forgetTarget() {
  perception_.resetTarget();
  grasp_mode_ = false;  // entered on a stable grasp of the map just forgotten
}

Decision BreyerPolicy::step(const Observation& obs, StepSnapshot& snap) {
  const auto t_step = StepClock::now();
  const StepStart start = beginStep(perception_, obs, snap);
  const Eigen::Vector3d& target_W = start.target_W;
  const GraspDetection& det = start.detection;
  const auto finish = [&](const Decision& d) {
    snap.decision = d;
    snap.timings.total_ms = msSince(t_step);
    return d;
  };

  grasp_mode_ = grasp_mode_ || !det.stable_grasps.empty();
  snap.mode = grasp_mode_ ? GoalMode::Grasp : GoalMode::Explore;
  if (!det.stable_grasps.empty() &&
      (start.target_xy - start.robot_xy).norm() <= config_.grasp_radius_m)
    return finish(graspBestStableHere(det, start.robot_xy, target_W));

  // Next-best view: every candidate's IG, then the best one with a reachable base goal.
  auto t0 = StepClock::now();
  const OccupancyGrid grid = perception_.navigationMap().grid();
  const Aabb& box = perception_.roughTarget_W();
  const double radius_m = (grasp_mode_ ? config_.grasp_view_radius_m : config_.view_radius_m) +
                          0.5 * (box.max_m.z() - box.min_m.z());
  const std::vector<ViewCandidate> candidates =
      sphereViewCandidates(perception_, grid, radius_m, config_, obs.intrinsics);
  snap.timings.ig_ms = msSince(t0);
  double best_gain = -1.0;
  for (const ViewCandidate& c : candidates) best_gain = std::max(best_gain, c.gain);
  const int window = config_.perception.stability.window_steps;
  if (best_gain < config_.min_gain && perception_.viewsIntegrated() > window)
    return finish(abortDecision(AbortReason::LowInformationGain, obs.base, target_W));

  t0 = StepClock::now();
  std::vector<BaseGoal> goals;
  for (const ViewCandidate& c : candidates) goals.push_back(c.goal);
  GoalPaths planned = planToFeasibleGoals(astar_, grid, goals, start.robot_xy, snap.goals);
  const std::vector<std::size_t> path_goal =
      snapshotSolvedPaths(planned, start.robot_xy, start.target_xy, snap.paths);
  snap.timings.astar_ms = msSince(t0);
  for (std::size_t p = 0; p < snap.paths.size(); ++p) {
    SnapshotPath& sp = snap.paths[p];
    const ViewCandidate& c = candidates[path_goal[p]];
    sp.views = c.views;
    sp.j_ig = sp.utility = c.gain;
    if (snap.chosen_path < 0 || sp.utility > snap.paths[std::size_t(snap.chosen_path)].utility)
      snap.chosen_path = static_cast<int>(p);
  }

  if (snap.chosen_path < 0)
    return finish(abortDecision(AbortReason::NoPath, obs.base, target_W));
  if (perception_.viewsIntegrated() >= config_.max_views)
    return finish(abortDecision(AbortReason::ViewBudget, obs.base, target_W));
  return finish(moveAlong(planned.results[path_goal[std::size_t(snap.chosen_path)]].path,
                          obs.base, target_W, config_.motion));
}

}  // namespace apm::core
