#pragma once
// Random baseline (section III, reference random.py): each step a random reachable base goal
// (seeded Rng) on the exploring circle, or on the grasp-mode circle once a stable grasp exists
// and the views cover at least grasp_mode_min_coverage_rad of azimuth around the target; in grasp
// mode, grasp the best stable grasp once within grasp_radius_m of the target.
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>

#include "apm/core/astar.hpp"
#include "apm/core/azimuth_coverage.hpp"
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
  double grasp_radius_m = 0.85;  // reference arm_activation_radius_goal
  // Grasp mode needs this much azimuth covered by the views (reference seen_theta_thresh).
  double grasp_mode_min_coverage_rad = std::numbers::pi / 4.0;
  int max_views = 30;
  std::uint64_t seed = 0;

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const RandomPolicyConfig&) const = default;
};

class RandomPolicy final : public Policy {
 public:
  using Config = RandomPolicyConfig;
  // Throws std::invalid_argument for a bad config or target box.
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
  AzimuthCoverage coverage_;
};

}  // namespace apm::core
