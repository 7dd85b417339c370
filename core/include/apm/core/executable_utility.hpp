#pragma once
// J_exec (eq. 3) over executable grasps only: R(g, goal) counts only for a (grasp, base yaw)
// whose arm the executability port finds free of the observed world.
// Lazy, so that a planning step stays cheap: per goal the (grasp, yaw) candidates with R > 0 are
// checked in descending R (ties: grasp order, then yaw order) until one is executable, at most
// max_checks_per_goal of them; J_exec is that candidate's R over the path length (0 if none).
// Since R orders the candidates, the first executable one is also the best executable one among
// those checked.
#include <span>
#include <string>

#include <Eigen/Core>

#include "apm/core/grasp.hpp"
#include "apm/core/grasp_executability.hpp"
#include "apm/core/path_utility.hpp"
#include "apm/core/reachability_source.hpp"

namespace apm::core {

struct ExecCheckConfig {
  bool enabled = true;         // false: J_exec from R alone (the paper's eq. 3)
  int max_checks_per_goal = 3; // executability checks per goal, best R first

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const ExecCheckConfig&) const = default;
};

struct ExecCheckStats {
  int checks = 0;         // executability checks run
  double check_ms = 0.0;  // their wall time
};

// As pathExecutionUtility (path_utility.hpp), with the lazy executability check described above.
[[nodiscard]] ExecUtility executablePathUtility(const ReachabilitySource& reach,
                                                const GraspExecutability& check,
                                                const ObservedWorld& world,
                                                std::span<const Grasp> grasps,
                                                const Eigen::Vector2d& goal_xy,
                                                const Eigen::Vector2d& target_xy,
                                                double path_length_m,
                                                const PathUtilityConfig& utility,
                                                const ExecCheckConfig& config,
                                                ExecCheckStats* stats = nullptr);

}  // namespace apm::core
