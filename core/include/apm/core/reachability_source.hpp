#pragma once
// The reachability port: how well the robot's arms can execute a grasp from a base pose
// (a precomputed reachability map on the TIAGo++; robot/ implements it). Used by J_exec (eq. 3).
#include "apm/core/grasp.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

class ReachabilitySource {
 public:
  virtual ~ReachabilitySource() = default;
  // R(g, base): the best score over the robot's arms of grasp frame T_W_G (VGN convention, see
  // grasp.hpp) executed from base pose `base`; 0 when unreachable. Constant time.
  [[nodiscard]] virtual double score(const Eigen::Isometry3d& T_W_G, const Pose2& base) const = 0;
};

}  // namespace apm::core
