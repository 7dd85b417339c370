#include "apm/core/path_utility.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace apm::core {

std::string PathUtilityConfig::validate() const {
  std::string err;
  if (!(min_distance_m > 0.0) || !std::isfinite(min_distance_m)) err += "min_distance_m ";
  if (!(min_exec_length_m > 0.0) || !std::isfinite(min_exec_length_m)) err += "min_exec_length_m ";
  if (reach_yaw_count < 1) err += "reach_yaw_count ";
  if (!(reach_yaw_span_rad >= 0.0) || !std::isfinite(reach_yaw_span_rad)) err += "reach_yaw_span_rad ";
  return err;
}

double pathInformationUtility(std::span<const ViewGain> views, const PathUtilityConfig& config) {
  const auto term = [&](const ViewGain& v) {
    if (!config.distance_weighting) return v.ig;
    const double d = std::max(v.dist_m, config.min_distance_m);
    return v.ig / (d * d);
  };
  if (!config.best_height_per_position) {
    double sum = 0.0;
    for (const auto& v : views) sum += term(v);
    return sum;
  }
  // Ordered map: the sum runs in position order, so it is reproducible bit for bit.
  std::map<int, double> best;
  for (const auto& v : views) {
    const double t = term(v);
    auto [it, inserted] = best.emplace(v.position_index, t);
    if (!inserted) it->second = std::max(it->second, t);
  }
  double sum = 0.0;
  for (const auto& [pos, t] : best) sum += t;
  return sum;
}

std::vector<double> reachYaws(const Eigen::Vector2d& base_xy, const Eigen::Vector2d& target_xy,
                              const PathUtilityConfig& config) {
  const Eigen::Vector2d to_target = target_xy - base_xy;
  const double facing = std::atan2(to_target.y(), to_target.x());
  std::vector<double> yaws;
  const int n = std::max(1, config.reach_yaw_count);
  yaws.reserve(static_cast<std::size_t>(n));
  if (n == 1) {
    yaws.push_back(facing);
    return yaws;
  }
  for (int i = 0; i < n; ++i) {
    const double offset = -0.5 * config.reach_yaw_span_rad +
                          config.reach_yaw_span_rad * static_cast<double>(i) / (n - 1);
    yaws.push_back(wrapAngle(facing + offset));
  }
  return yaws;
}

ReachQuery bestReach(const ReachabilitySource& reach, const Eigen::Isometry3d& T_W_G,
                     const Eigen::Vector2d& base_xy, const Eigen::Vector2d& target_xy,
                     const PathUtilityConfig& config) {
  return bestReachOver(reach, T_W_G, base_xy, reachYaws(base_xy, target_xy, config));
}

ReachQuery bestReachOver(const ReachabilitySource& reach, const Eigen::Isometry3d& T_W_G,
                         const Eigen::Vector2d& base_xy, std::span<const double> yaws) {
  // Default: facing the target (the middle yaw for odd counts).
  ReachQuery best{0.0, yaws[yaws.size() / 2]};
  for (const double yaw : yaws) {
    const double s = reach.score(T_W_G, Pose2{base_xy.x(), base_xy.y(), yaw});
    if (s > best.score) best = {s, yaw};
  }
  return best;
}

double execLengthDivisor(double path_length_m, const PathUtilityConfig& config) {
  return config.distance_weighting ? std::max(path_length_m, config.min_exec_length_m) : 1.0;
}

ExecUtility pathExecutionUtility(const ReachabilitySource& reach, std::span<const Grasp> grasps,
                                 const Eigen::Vector2d& goal_xy, const Eigen::Vector2d& target_xy,
                                 double path_length_m, const PathUtilityConfig& config) {
  ExecUtility out;
  const Eigen::Vector2d d = target_xy - goal_xy;
  out.base_yaw_rad = std::atan2(d.y(), d.x());
  const std::vector<double> yaws = reachYaws(goal_xy, target_xy, config);  // the same per grasp
  const bool quality_first = config.grasp_choice == GraspChoice::BestQualityReachable;
  double max_reach = 0.0;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const ReachQuery q = bestReachOver(reach, grasps[g].T_W_G, goal_xy, yaws);
    max_reach = std::max(max_reach, q.score);
    const bool take = quality_first ? (out.best_grasp < 0 && q.score > 0.0) : q.score > out.best_reach;
    if (take) {
      out.best_reach = q.score;
      out.best_grasp = static_cast<int>(g);
      out.base_yaw_rad = q.yaw_rad;
    }
  }
  out.j_exec = max_reach / execLengthDivisor(path_length_m, config);
  return out;
}

}  // namespace apm::core
