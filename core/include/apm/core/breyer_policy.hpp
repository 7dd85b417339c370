#pragma once
// Breyer et al. 2022 baseline (section III, active_grasp adapted to a mobile base): next-best-view
// on a circle of view_radius_m around the target (at every camera height, the better kept): the
// base drives (A*) to the single view with the highest rear-side IG. Once a stable grasp exists:
// grasp it if it is within reach from where the robot stands (R > 0 over the base yaws), else
// drive to the grasp-circle goal from which it reaches best. Without a reachability source it
// grasps within fallback_grasp_radius_m of the target.
#include <memory>
#include <string>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/path_utility.hpp"
#include "apm/core/path_views.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/policy_steps.hpp"
#include "apm/core/reachability_source.hpp"

namespace apm::core {

struct BreyerPolicyConfig {
  PerceptionConfig perception;
  BaseGoalConfig goals;        // explore_radius_m = the view circle (1 m)
  GridAStarConfig astar;
  PathViewConfig views;        // heights and camera offset of the views
  InformationGainConfig ig;
  PathUtilityConfig reach;     // base yaws for R
  BaseMotionConfig motion;
  double fallback_grasp_radius_m = 0.85;
  int max_views = 30;
  bool operator==(const BreyerPolicyConfig&) const = default;
};

class BreyerPolicy final : public Policy {
 public:
  using Config = BreyerPolicyConfig;
  BreyerPolicy(const Aabb& rough_target_W, std::shared_ptr<const ReachabilitySource> reach,
               std::shared_ptr<const GraspDetector> detector = nullptr,
               const Config& config = Config{});
  Decision step(const Observation& observation, StepSnapshot& out) override;
  void reset() override;
  void forgetTarget() override;
  [[nodiscard]] std::string name() const override { return "Breyer"; }

 private:
  Config config_;
  std::shared_ptr<const ReachabilitySource> reach_;
  Perception perception_;
  GridAStar astar_;
};

}  // namespace apm::core
