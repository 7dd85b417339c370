#pragma once
// Random baseline (section III): each step a random reachable base goal (seeded Rng) on the
// exploring circle, or the grasp-mode circle once a stable grasp exists; grasp the best stable
// grasp once within grasp_radius_m of the target.
#include <cstdint>
#include <memory>
#include <string>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/policy_steps.hpp"
#include "apm/core/random.hpp"

namespace apm::core {

struct RandomPolicyConfig {
  PerceptionConfig perception;
  BaseGoalConfig goals;
  GridAStarConfig astar;
  BaseMotionConfig motion;
  double grasp_radius_m = 0.85;
  int max_views = 30;
  std::uint64_t seed = 0;
  bool operator==(const RandomPolicyConfig&) const = default;
};

class RandomPolicy final : public Policy {
 public:
  using Config = RandomPolicyConfig;
  RandomPolicy(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector = nullptr,
               const Config& config = Config{});
  Decision step(const Observation& observation, StepSnapshot& out) override;
  void reset() override;  // also restarts the random stream from the seed
  void forgetTarget() override;
  [[nodiscard]] std::string name() const override { return "Random"; }

 private:
  Config config_;
  Perception perception_;
  GridAStar astar_;
  Rng rng_;
};

}  // namespace apm::core
