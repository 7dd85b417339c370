#include "policy_factory.hpp"

#include <stdexcept>
#include <utility>
#include <variant>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/io/planner_config_json.hpp"

namespace apm::experiments {
namespace {

using PolicyConfig = std::variant<core::NaivePolicyConfig, core::RandomPolicyConfig,
                                  core::BreyerPolicyConfig, core::ActPerMoMaConfig>;

// The policy's configuration and its grasp detector's, as an episode runs them.
struct PolicyConfigs {
  PolicyConfig policy;
  core::AntipodalGraspDetectorConfig detector;
};

bool isActPerMoMa(const std::string& policy) {
  return policy == "actpermoma" || policy == "actpermoma_ig_only" ||
         policy == "actpermoma_no_weights";
}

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

void applyPlannerOverrides(const PolicyOverrides& o, core::ActPerMoMaConfig& c) {
  if (o.ig_weight) c.ig_weight = *o.ig_weight;
  if (o.momentum) {
    // The reference explores with half the grasp-mode momentum (gain weight 0.5).
    c.momentum.grasp_mode_momentum = *o.momentum;
    c.momentum.explore_momentum = 0.5 * *o.momentum;
  }
}

// The defaults, the view budget, the deterministic settings and the spec's overrides.
PolicyConfigs specConfigs(const EpisodeSpec& spec, int max_views) {
  PolicyConfigs out;
  const auto common = [&](auto& c) {
    c.max_views = max_views;
    makeDeterministic(c.astar);
    applyPerceptionOverrides(spec.overrides, c.perception, out.detector);
  };
  if (spec.policy == "naive") {
    rejectPlannerOverrides(spec);
    core::NaivePolicyConfig c;
    common(c);
    out.policy = c;
  } else if (spec.policy == "random") {
    rejectPlannerOverrides(spec);
    core::RandomPolicyConfig c;
    common(c);
    c.seed = spec.seed ^ 0x72616e646f6dULL;  // "random": its own stream, derived from the episode
    out.policy = c;
  } else if (spec.policy == "breyer") {
    rejectPlannerOverrides(spec);
    core::BreyerPolicyConfig c;
    common(c);
    c.ig.num_threads = 1;
    out.policy = c;
  } else if (isActPerMoMa(spec.policy)) {
    core::ActPerMoMaConfig c;
    common(c);
    c.ig.num_threads = 1;
    c.ig_only = spec.policy == "actpermoma_ig_only";
    c.no_weights = spec.policy == "actpermoma_no_weights";
    applyPlannerOverrides(spec.overrides, c);
    if (const auto e = c.validate(); !e.empty())
      throw std::invalid_argument("policy '" + spec.policy + "': " + e);
    out.policy = c;
  } else {
    std::string known;
    for (const auto& n : policyNames()) known.append(known.empty() ? "" : ", ").append(n);
    throw std::invalid_argument("unknown policy '" + spec.policy + "' (known: " + known + ")");
  }
  return out;
}

nlohmann::json configJson(const PolicyConfigs& c) {
  nlohmann::json j = std::visit([](const auto& p) { return io::toJson(p); }, c.policy);
  j["grasp_detector"] = io::toJson(c.detector);
  return j;
}

nlohmann::json::json_pointer pointerOf(const std::string& dotted) {
  std::string p = "/";
  for (const char ch : dotted) p.push_back(ch == '.' ? '/' : ch);
  return nlohmann::json::json_pointer(p);
}

// A fixed setting may be given only the value it already has (a config sent back as it ran).
void rejectFixed(const std::string& policy, const nlohmann::json& params,
                 const nlohmann::json& built) {
  for (const FixedSetting& f : fixedPolicySettings(policy)) {
    const auto ptr = pointerOf(f.path);
    if (params.contains(ptr) && params.at(ptr) != built.at(ptr))
      throw OverrideError("params." + f.path, "params." + f.path + " is " + f.reason);
  }
}

// params read over the configs with io's strict reader ("params.<path>" in its errors), each
// struct validated as it is read.
void applyParams(const nlohmann::json& params, PolicyConfigs& c) {
  nlohmann::json policy_params = params;
  policy_params.erase("grasp_detector");
  try {
    std::visit([&](auto& p) { io::fromJson(policy_params, p, "params"); }, c.policy);
    if (const auto it = params.find("grasp_detector"); it != params.end())
      io::fromJson(*it, c.detector, "params.grasp_detector");
  } catch (const std::runtime_error& e) {
    throw OverrideError::fromReader(e.what(), "params");
  } catch (const std::invalid_argument& e) {
    throw OverrideError::fromReader(e.what(), "params");
  }
}

PolicyConfigs configsFor(const EpisodeSpec& spec, int max_views, const nlohmann::json& params) {
  PolicyConfigs c = specConfigs(spec, max_views);
  if (params.is_null() || (params.is_object() && params.empty())) return c;
  if (!params.is_object()) throw OverrideError("params", "params must be an object");
  rejectFixed(spec.policy, params, configJson(c));
  applyParams(params, c);
  return c;
}

int maxViewsOf(const PolicyConfig& c) {
  return std::visit([](const auto& p) { return p.max_views; }, c);
}

}  // namespace

std::vector<FixedSetting> fixedPolicySettings(const std::string& policy) {
  static const std::string same_seed = "fixed so that the same seed gives the same episode";
  std::vector<FixedSetting> fixed{{"astar.max_time_per_goal_s", same_seed}};
  if (policy == "breyer" || isActPerMoMa(policy)) fixed.push_back({"ig.num_threads", same_seed});
  if (policy == "random")
    fixed.push_back({"seed", same_seed + " (derived from the episode's seed)"});
  if (isActPerMoMa(policy)) {
    static const std::string by_name =
        "set by the policy's name (actpermoma, actpermoma_ig_only, actpermoma_no_weights)";
    fixed.push_back({"ig_only", by_name});
    fixed.push_back({"no_weights", by_name});
  }
  return fixed;
}

nlohmann::json defaultPolicyConfig(const std::string& policy, const EpisodeRunnerConfig& config) {
  EpisodeSpec spec;
  spec.policy = policy;
  return policyConfigJson(spec, config.max_views);
}

nlohmann::json policyConfigJson(const EpisodeSpec& spec, int max_views,
                                const nlohmann::json& params) {
  return configJson(configsFor(spec, max_views, params));
}

BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                       std::shared_ptr<const core::ReachabilitySource> reach, int max_views,
                       std::shared_ptr<const core::GraspExecutability> exec,
                       const nlohmann::json& params) {
  const PolicyConfigs c = configsFor(spec, max_views, params);
  if (const auto e = c.detector.validate(); !e.empty())
    throw std::invalid_argument("grasp detector: " + e);
  const auto detector = std::make_shared<const core::AntipodalGraspDetector>(c.detector);
  BuiltPolicy built;
  built.config = configJson(c);
  built.max_views = maxViewsOf(c.policy);
  if (const auto* naive = std::get_if<core::NaivePolicyConfig>(&c.policy))
    built.policy = std::make_unique<core::NaivePolicy>(rough_target_W, detector, *naive);
  else if (const auto* random = std::get_if<core::RandomPolicyConfig>(&c.policy))
    built.policy = std::make_unique<core::RandomPolicy>(rough_target_W, detector, *random);
  else if (const auto* breyer = std::get_if<core::BreyerPolicyConfig>(&c.policy))
    built.policy = std::make_unique<core::BreyerPolicy>(rough_target_W, detector, *breyer);
  else
    built.policy = std::make_unique<core::ActPerMoMaPolicy>(
        rough_target_W, std::move(reach), detector, std::get<core::ActPerMoMaConfig>(c.policy),
        std::move(exec));
  return built;
}

}  // namespace apm::experiments
