#pragma once
// The ActPerMoMa policy (paper section II): one receding-horizon step
//  1. integrate the new depth image (TSDF + navigation map);
//  2. detect grasps (top grasps dropped as perception's config says), keep the stable ones (n_stab);
//  3. mode: Grasp once a stable grasp exists and the covered azimuth is >= pi/4, else Explore;
//     sample N_b base goals (1.0 m / 0.75 m) against the observed grid;
//  4. A* to every feasible goal (unreachable goals are dropped);
//  5. camera views along every path and their rear-side IG (one RearSideInformationGain per
//     step; views shared by several paths are evaluated once);
//  6. J_IG (eq. 2) and, in grasp mode, J_exec (eq. 3) per path;
//  7. tau* = argmax w_IG J_IG + w_exec J_exec (eq. 1) with momentum and the deadlock guard;
//  8. Grasp if the robot is within arm_activation_radius_m of tau*'s goal, its J_exec exceeds
//     exec_threshold and a grasp is executable from where the robot stands (or, as the authors,
//     once any path's J_exec > 0: activate_on_any_reach), Abort once the view budget is spent,
//     else Move along tau*.
// With an executability port (grasp_executability.hpp) and exec_check.enabled, J_exec and the
// activation count only grasps whose IK solution keeps the arm clear of the observed world
// (executable_utility.hpp, observed_world.hpp).
// Ablations (section III): ig_only (no J_exec; grasp the best stable grasp once in grasp mode and
// within ig_only_grasp_radius_m of the target), no_weights (no path-length scaling in eq. 2, 3).
#include <memory>
#include <numbers>
#include <string>

#include "apm/core/astar.hpp"
#include "apm/core/azimuth_coverage.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/executable_utility.hpp"
#include "apm/core/grasp_executability.hpp"
#include "apm/core/observed_world.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/momentum.hpp"
#include "apm/core/path_utility.hpp"
#include "apm/core/path_views.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/policy_steps.hpp"
#include "apm/core/reachability_source.hpp"

namespace apm::core {

struct ActPerMoMaConfig {
  PerceptionConfig perception;
  BaseGoalConfig goals;
  GridAStarConfig astar;
  PathViewConfig views;
  // The reference's IG ray pattern with the pixel step taken at each view's own range
  // (PixelStepRule::PerView; see information_gain.hpp): the reference scores only views on its
  // 1.9 m view sphere, where its fixed step is one voxel at the view's range; views along paths
  // stand nearer. PixelStepRule::FixedRange gives the reference's step at every distance.
  InformationGainConfig ig = [] {
    InformationGainConfig c;
    c.pixel_step_rule = PixelStepRule::PerView;
    return c;
  }();
  PathUtilityConfig utility;
  MomentumConfig momentum;
  BaseMotionConfig motion;
  ExecCheckConfig exec_check;
  ObservedWorldConfig observed_world;
  double ig_weight = 0.2;    // w_IG, paper's best setting
  double exec_weight = 1.0;  // w_exec (reference: reachability added with weight 1)
  double grasp_mode_min_coverage_rad = std::numbers::pi / 4.0;
  double exec_threshold = 0.0;           // grasp only if J_exec of tau* is above this
  double arm_activation_radius_m = 0.10; // reference: base within 0.10 m of the goal
  int max_views = 30;                    // view budget (reference episode budget)
  bool ig_only = false;                  // ablation: no J_exec
  double ig_only_grasp_radius_m = 0.85;  // ig_only: grasp within this of the target
  bool no_weights = false;               // ablation: no path-length scaling
  // The authors' arm activation: at tau*'s goal once any path's J_exec > 0, with tau*'s
  // best-reach grasp (else the best-quality one). false: tau*'s own J_exec must exceed
  // exec_threshold (and, checking executability, a grasp must be executable from where the
  // robot stands).
  bool activate_on_any_reach = false;

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const ActPerMoMaConfig&) const = default;
};

class ActPerMoMaPolicy final : public Policy {
 public:
  using Config = ActPerMoMaConfig;

  // reach: the reachability port (null: J_exec is 0, so only ig_only can grasp);
  // detector: the grasp detector port (null: AntipodalGraspDetector with defaults);
  // exec: the executability port (null: every grasp with R > 0 counts as executable).
  // Throws std::invalid_argument for a bad config or target box.
  ActPerMoMaPolicy(const Aabb& rough_target_W, std::shared_ptr<const ReachabilitySource> reach,
                   std::shared_ptr<const GraspDetector> detector = nullptr,
                   const Config& config = Config{},
                   std::shared_ptr<const GraspExecutability> exec = nullptr);

  Decision step(const Observation& observation, StepSnapshot& out) override;
  void reset() override;
  void forgetTarget() override;
  [[nodiscard]] std::string name() const override;

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const Perception& perception() const { return perception_; }
  [[nodiscard]] int viewsUsed() const { return perception_.viewsIntegrated(); }

 private:
  Config config_;
  std::shared_ptr<const ReachabilitySource> reach_;
  std::shared_ptr<const GraspExecutability> exec_;
  Perception perception_;
  GridAStar astar_;
  MomentumSelector momentum_;
  AzimuthCoverage coverage_;
};

}  // namespace apm::core
