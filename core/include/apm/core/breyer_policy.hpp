#pragma once
// Breyer et al. 2022 baseline (section III; reference active_grasp.py, active_grasp adapted to a
// mobile base). No reachability map. Each step:
//  - grasp mode starts once a stable grasp exists and lasts the episode;
//  - grasp the best stable grasp if there is one and the base is within grasp_radius_m of the
//    target;
//  - else score the next-best-view candidates: on a sphere around the rough box's centre of
//    radius view_radius_m (grasp mode: grasp_view_radius_m) + half the box height, one view per
//    goal azimuth and camera height (looking at the centre); per azimuth the better height is
//    kept and its base goal stands under the view (the reference's choice; the camera then sits
//    camera_forward ahead of it);
//  - abort (LowInformationGain) if the best view's IG is below min_gain, except during the first
//    T = perception.stability.window_steps views (the reference's window_size);
//  - drive (A*) toward the best view whose base goal is reachable.
#include <memory>
#include <string>
#include <vector>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/policy_steps.hpp"

namespace apm::core {

struct BreyerPolicyConfig {
  PerceptionConfig perception;
  BaseGoalConfig goals;  // num_goals = view azimuths, first_azimuth_rad, footprint rules; the
                         // radii are replaced by the views' horizontal distances
  GridAStarConfig astar;
  InformationGainConfig ig;
  BaseMotionConfig motion;
  std::vector<double> camera_heights_m{1.08, 1.42};  // reference: lowest and highest camera
  double view_radius_m = 1.0;        // reference base_goals_radius_ig (+ box height / 2)
  double grasp_view_radius_m = 0.85; // reference base_goals_radius_grasp + 0.1 (+ box height / 2)
  double grasp_radius_m = 0.85;      // reference arm_activation_radius_goal
  double min_gain = 25.0;            // reference min_gain: IG in voxels
  int max_views = 30;

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const BreyerPolicyConfig&) const = default;
};

class BreyerPolicy final : public Policy {
 public:
  using Config = BreyerPolicyConfig;
  // Throws std::invalid_argument for a bad config or target box.
  BreyerPolicy(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector = nullptr,
               const Config& config = Config{});
  Decision step(const Observation& observation, StepSnapshot& out) override;
  void reset() override;
  void forgetTarget() override;
  [[nodiscard]] std::string name() const override { return "Breyer"; }

 private:
  Config config_;
  Perception perception_;
  GridAStar astar_;
  bool grasp_mode_ = false;
};

}  // namespace apm::core
