#pragma once
// The two path utilities of eq. (1):
//  J_IG(tau)   = sum over the views p of tau of IG_rear(p) / dist(p)^2          (eq. 2)
//  J_exec(tau) = max over stable grasps g of R(g, goal(tau)) / len(tau)          (eq. 3)
// dist is clamped at min_distance_m (a view under the robot would explode the ratio); len only at
// min_exec_length_m, as the reference divides R by the raw path length: a robot standing on a
// goal that reaches a grasp makes that goal win, which is how its arm gets activated (within
// 0.10 m of the chosen goal) instead of the robot circling on to the next goal.
// distance_weighting = false is the "no-weights" ablation: plain sum and plain max.
// R(g, goal) is arm-agnostic (the ReachabilitySource takes the best arm) and, as the reference,
// the best over reach_yaw_count base yaws spread over reach_yaw_span_rad around facing the target.
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apm/core/grasp.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/reachability_source.hpp"

namespace apm::core {

// Which of a path's grasps the arm executes at its goal. J_exec is eq. (3) either way.
enum class GraspChoice {
  BestReach,             // the authors': the grasp with the highest R
  BestQualityReachable,  // the highest-quality grasp with R > 0 (the detector's ranking first)
};

struct PathUtilityConfig {
  GraspChoice grasp_choice = GraspChoice::BestReach;
  bool distance_weighting = true;  // false: no-weights ablation (section III)
  double min_distance_m = 0.3;     // clamp of eq. (2)'s dist (reference min_path_length)
  double min_exec_length_m = 0.01; // clamp of eq. (3)'s len: none in the reference (1 cm keeps
                                   // the ratio finite for a robot on its goal)
  // Views of one position at several camera heights: only the best counts (reference
  // max_over_height); false sums them all.
  bool best_height_per_position = true;
  int reach_yaw_count = 5;                             // reference: 5 base yaws
  double reach_yaw_span_rad = std::numbers::pi;        // spread over [-pi/2, pi/2]

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const PathUtilityConfig&) const = default;
};

struct ViewGain {
  double ig = 0.0;          // IG_rear of the view (voxels)
  double dist_m = 0.0;      // path length to the view (clamped here)
  int position_index = 0;   // views sharing it are heights of one position
};

// eq. (2).
[[nodiscard]] double pathInformationUtility(std::span<const ViewGain> views,
                                            const PathUtilityConfig& config = {});

// The base yaws tried for a grasp from `base_xy`: facing target_xy, plus offsets evenly spread
// over the span (one yaw: facing only).
[[nodiscard]] std::vector<double> reachYaws(const Eigen::Vector2d& base_xy,
                                            const Eigen::Vector2d& target_xy,
                                            const PathUtilityConfig& config = {});

struct ReachQuery {
  double score = 0.0;    // max over yaws of R
  double yaw_rad = 0.0;  // the yaw reaching it (facing the target when score = 0)
};
[[nodiscard]] ReachQuery bestReach(const ReachabilitySource& reach, const Eigen::Isometry3d& T_W_G,
                                   const Eigen::Vector2d& base_xy, const Eigen::Vector2d& target_xy,
                                   const PathUtilityConfig& config = {});
// The same over given yaws (reachYaws' for base_xy), for callers that score many grasps there.
[[nodiscard]] ReachQuery bestReachOver(const ReachabilitySource& reach,
                                       const Eigen::Isometry3d& T_W_G,
                                       const Eigen::Vector2d& base_xy,
                                       std::span<const double> yaws);

struct ExecUtility {
  double j_exec = 0.0;       // eq. (3)
  int best_grasp = -1;       // the grasp to execute (grasp_choice), index into the grasps; -1
                             // when none reaches (R = 0)
  double best_reach = 0.0;   // its R
  double base_yaw_rad = 0.0; // its best yaw
};
// eq. (3)'s divisor: the clamped path length, or 1 without distance weighting.
[[nodiscard]] double execLengthDivisor(double path_length_m, const PathUtilityConfig& config);

// eq. (3) for a path of length path_length_m ending at goal_xy; `grasps` are the stable ones.
// Ties keep the earlier grasp (the tracker orders them by quality), so BestQualityReachable takes
// the first grasp with R > 0.
[[nodiscard]] ExecUtility pathExecutionUtility(const ReachabilitySource& reach,
                                               std::span<const Grasp> grasps,
                                               const Eigen::Vector2d& goal_xy,
                                               const Eigen::Vector2d& target_xy,
                                               double path_length_m,
                                               const PathUtilityConfig& config = {});

}  // namespace apm::core
