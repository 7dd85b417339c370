#pragma once
// Naive baseline (section III, reference naive.py): drive straight toward the target along A*
// (to the point approach_radius_m from the target on the line to the robot); once within
// grasp_radius_m of the target, grasp the best stable grasp if there is one, else abort at once
// (AbortReason::NoGraspInReach).
#include <memory>
#include <string>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/policy_steps.hpp"

namespace apm::core {

struct NaivePolicyConfig {
  PerceptionConfig perception;
  BaseGoalConfig goals;  // footprint rules; num_goals for the fallback ring
  GridAStarConfig astar;
  BaseMotionConfig motion;
  double approach_radius_m = 0.75;  // where it stops (the grasp-mode radius)
  double grasp_radius_m = 0.85;     // reference arm_activation_radius_goal
  int max_views = 30;
  bool operator==(const NaivePolicyConfig&) const = default;
};

class NaivePolicy final : public Policy {
 public:
  using Config = NaivePolicyConfig;
  NaivePolicy(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector = nullptr,
              const Config& config = Config{});
  Decision step(const Observation& observation, StepSnapshot& out) override;
  void reset() override;
  void forgetTarget() override;
  [[nodiscard]] std::string name() const override { return "Naive"; }

 private:
  Config config_;
  Perception perception_;
  GridAStar astar_;
};

}  // namespace apm::core
