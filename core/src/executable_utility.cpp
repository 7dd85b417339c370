#include "apm/core/executable_utility.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

namespace apm::core {

std::string ExecCheckConfig::validate() const {
  return max_checks_per_goal < 1 ? "max_checks_per_goal " : "";
}

ExecUtility executablePathUtility(const ReachabilitySource& reach, const GraspExecutability& check,
                                  const ObservedWorld& world, std::span<const Grasp> grasps,
                                  const Eigen::Vector2d& goal_xy, const Eigen::Vector2d& target_xy,
                                  double path_length_m, const PathUtilityConfig& utility,
                                  const ExecCheckConfig& config, ExecCheckStats* stats) {
  struct Candidate {
    double score;
    int grasp;
    double yaw_rad;
  };
  std::vector<Candidate> candidates;
  const std::vector<double> yaws = reachYaws(goal_xy, target_xy, utility);
  for (std::size_t g = 0; g < grasps.size(); ++g)
    for (const double yaw : yaws) {
      const double s = reach.score(grasps[g].T_W_G, Pose2{goal_xy.x(), goal_xy.y(), yaw});
      if (s > 0.0) candidates.push_back({s, static_cast<int>(g), yaw});
    }
  // Checked in the order the choice prefers: by R, or by the detector's ranking, then R.
  const bool quality_first = utility.grasp_choice == GraspChoice::BestQualityReachable;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [quality_first](const Candidate& a, const Candidate& b) {
                     if (quality_first && a.grasp != b.grasp) return a.grasp < b.grasp;
                     return a.score > b.score;
                   });

  ExecUtility out;
  out.base_yaw_rad = yaws[yaws.size() / 2];  // facing the target
  const auto n = std::min(candidates.size(), static_cast<std::size_t>(config.max_checks_per_goal));
  for (std::size_t c = 0; c < n; ++c) {
    const Candidate& k = candidates[c];
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = check.executable(grasps[static_cast<std::size_t>(k.grasp)].T_W_G,
                                     Pose2{goal_xy.x(), goal_xy.y(), k.yaw_rad}, world);
    if (stats) {
      ++stats->checks;
      stats->check_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    if (!ok) continue;
    out.best_reach = k.score;
    out.best_grasp = k.grasp;
    out.base_yaw_rad = k.yaw_rad;
    break;
  }
  out.j_exec = out.best_reach / execLengthDivisor(path_length_m, utility);
  return out;
}

}  // namespace apm::core
