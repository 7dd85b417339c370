#pragma once
// The TIAGo++ reachability map behind core's ReachabilitySource port: converts core's grasp
// frame (VGN convention: z = approach, y = closing) to the TIAGo++ grasping frame (x = approach,
// y = closing) and takes the best of both arms.
#include <memory>

#include "apm/core/reachability_source.hpp"
#include "apm/robot/reachability_map.hpp"

namespace apm::robot {

// R_G_T: TIAGo++ grasping-frame axes expressed in the VGN grasp frame (x_T = z_G, y_T = y_G,
// z_T = -x_G).
Eigen::Matrix3d tiagoFromVgnGraspRotation();

class TiagoReachability final : public core::ReachabilitySource {
 public:
  explicit TiagoReachability(std::shared_ptr<const ReachabilityMap> map) : map_(std::move(map)) {}

  [[nodiscard]] double score(const Eigen::Isometry3d& T_W_G, const core::Pose2& base) const override;

 private:
  std::shared_ptr<const ReachabilityMap> map_;
};

}  // namespace apm::robot
