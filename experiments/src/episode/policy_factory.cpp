#include "policy_factory.hpp"

#include <stdexcept>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/io/planner_config_json.hpp"

namespace apm::experiments {
namespace {

// Bit-for-bit reruns: A* stops on its expansion budget only, never on the wall clock.
void makeDeterministic(core::GridAStarConfig& astar) { astar.max_time_per_goal_s = 0.0; }

void applyPerceptionOverrides(const PolicyOverrides& o, core::PerceptionConfig& perception,
                              core::AntipodalGraspDetectorConfig& detector) {
  if (o.quality_threshold) {
    if (!(*o.quality_threshold > 0.0 && *o.quality_threshold < 1.0))
      throw std::invalid_argument("quality_threshold override must be in (0, 1)");
    perception.stability.quality_threshold = *o.quality_threshold;
    detector.quality_threshold = *o.quality_threshold;
  }
  if (o.stable_window) {
    if (*o.stable_window < 1 || *o.stable_window > 100)
      throw std::invalid_argument("stable_window override must be in [1, 100]");
    perception.stability.window_steps = *o.stable_window;
  }
}

void rejectPlannerOverrides(const EpisodeSpec& spec) {
  if (spec.overrides.ig_weight || spec.overrides.momentum)
    throw std::invalid_argument("policy '" + spec.policy +
                                "' has no IG weight or momentum to override");
}

}  // namespace

BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                       std::shared_ptr<const core::ReachabilitySource> reach, int max_views,
                       std::shared_ptr<const core::GraspExecutability> exec) {
  core::AntipodalGraspDetectorConfig detector_config;
  BuiltPolicy built;
  auto detector = [&] {
    if (const auto e = detector_config.validate(); !e.empty())
      throw std::invalid_argument("grasp detector: " + e);
    return std::make_shared<const core::AntipodalGraspDetector>(detector_config);
  };
  if (spec.policy == "naive") {
    rejectPlannerOverrides(spec);
    core::NaivePolicyConfig c;
    c.max_views = max_views;
    makeDeterministic(c.astar);
    applyPerceptionOverrides(spec.overrides, c.perception, detector_config);
    built.policy = std::make_unique<core::NaivePolicy>(rough_target_W, detector(), c);
    built.config = io::toJson(c);
  } else if (spec.policy == "random") {
    rejectPlannerOverrides(spec);
    core::RandomPolicyConfig c;
    c.max_views = max_views;
    c.seed = spec.seed ^ 0x72616e646f6dULL;  // "random": its own stream, derived from the episode
    makeDeterministic(c.astar);
    applyPerceptionOverrides(spec.overrides, c.perception, detector_config);
    built.policy = std::make_unique<core::RandomPolicy>(rough_target_W, detector(), c);
    built.config = io::toJson(c);
  } else if (spec.policy == "breyer") {
    rejectPlannerOverrides(spec);
    core::BreyerPolicyConfig c;
    c.max_views = max_views;
    makeDeterministic(c.astar);
    c.ig.num_threads = 1;
    applyPerceptionOverrides(spec.overrides, c.perception, detector_config);
    built.policy = std::make_unique<core::BreyerPolicy>(rough_target_W, detector(), c);
    built.config = io::toJson(c);
  } else if (spec.policy == "actpermoma" || spec.policy == "actpermoma_ig_only" ||
             spec.policy == "actpermoma_no_weights") {
    core::ActPerMoMaConfig c;
    c.max_views = max_views;
    makeDeterministic(c.astar);
    c.ig.num_threads = 1;
    c.ig_only = spec.policy == "actpermoma_ig_only";
    c.no_weights = spec.policy == "actpermoma_no_weights";
    applyPerceptionOverrides(spec.overrides, c.perception, detector_config);
    if (spec.overrides.ig_weight) c.ig_weight = *spec.overrides.ig_weight;
    if (spec.overrides.momentum) {
      // The reference explores with half the grasp-mode momentum (gain weight 0.5).
      c.momentum.grasp_mode_momentum = *spec.overrides.momentum;
      c.momentum.explore_momentum = 0.5 * *spec.overrides.momentum;
    }
    if (const auto e = c.validate(); !e.empty())
      throw std::invalid_argument("policy '" + spec.policy + "': " + e);
    built.policy =
        std::make_unique<core::ActPerMoMaPolicy>(rough_target_W, reach, detector(), c, std::move(exec));
    built.config = io::toJson(c);
  } else {
    std::string known;
    for (const auto& n : policyNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown policy '" + spec.policy + "' (known: " + known + ")");
  }
  built.config["grasp_detector"] = io::toJson(detector_config);
  return built;
}

}  // namespace apm::experiments
