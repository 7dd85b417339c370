#include "policy_factory.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>
#include <variant>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/io/vgn_detector_config_json.hpp"
#include "vgn_network_cache.hpp"

namespace apm::experiments {
namespace {

using PolicyConfig = std::variant<core::NaivePolicyConfig, core::RandomPolicyConfig,
                                  core::BreyerPolicyConfig, core::ActPerMoMaConfig>;

// The learnt detector as an episode runs it: its config, its network's and the weights file.
struct VgnChoice {
  core::VgnGraspDetectorConfig config;
  core::VgnNetworkConfig network;
  std::filesystem::path weights;  // resolved
  SharedVgnNetwork loaded;
};

// The policy's configuration and its grasp detector's, as an episode runs them. `detector` is
// the geometric one's (with the learnt one it supplies the gripper, q_th and the filters).
struct PolicyConfigs {
  PolicyConfig policy;
  core::AntipodalGraspDetectorConfig detector;
  GraspDetectorKind kind = GraspDetectorKind::Geometric;
  std::optional<VgnChoice> vgn;  // set when kind is Vgn
  EpisodeSetup setup;            // what the configs were made for
};

const std::string kFixedForSeed = "fixed so that the same seed gives the same episode";

bool isActPerMoMa(const std::string& policy) { return isActPerMoMaPolicy(policy); }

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

// The setup's grasp rule: the policy drops top grasps after detection (before the stability
// check, as the authors' ActPerMoMa) or, when the setup says so, inside the detector (before its
// non-maximum suppression; the learnt detector takes the rule from the geometric config).
void applyGraspRule(const EpisodeSetup& setup, const std::string& policy,
                    core::PerceptionConfig& perception, core::AntipodalGraspDetectorConfig& detector) {
  const bool drops = dropsTopGrasps(setup.grasp_rule, policy);
  perception.top_grasp_max_angle_rad = drops ? kTopGraspAngleFromDownRad : 0.0;
  detector.reject_top_grasps = drops && setup.top_grasps_dropped_in_detector;
  detector.table_check = setup.table_check;
  if (detector.reject_top_grasps) detector.top_grasp_min_down_z = std::cos(kTopGraspAngleFromDownRad);
}

// The defaults, the setup (view budget, grasp rule, executability check), the deterministic
// settings and the spec's overrides.
PolicyConfigs specConfigs(const EpisodeSpec& spec, const EpisodeSetup& setup) {
  PolicyConfigs out;
  out.setup = setup;
  const auto common = [&](auto& c) {
    c.max_views = setup.max_views;
    makeDeterministic(c.astar);
    applyPerceptionOverrides(spec.overrides, c.perception, out.detector);
    applyGraspRule(setup, spec.policy, c.perception, out.detector);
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
    // Without our executability check the policy is the authors': J_exec from the map alone and
    // their arm activation.
    c.exec_check.enabled = setup.exec_check;
    c.activate_on_any_reach = !setup.exec_check;
    c.utility.grasp_choice = setup.grasp_choice;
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

nlohmann::json vgnJson(const VgnChoice& v) {
  nlohmann::json j = io::toJson(v.config);
  core::VgnNetworkConfig used = v.network;
  used.kernel = v.loaded.network->gemmKernel();  // "best" stored as the kernel it chose
  j["network"] = io::toJson(used);
  j["weights"] = v.weights.string();
  j["weights_digest"] = v.loaded.digest;
  return j;
}

nlohmann::json configJson(const PolicyConfigs& c) {
  nlohmann::json j = std::visit([](const auto& p) { return io::toJson(p); }, c.policy);
  j["grasp_detector"] = io::toJson(c.detector);
  j["detector"] = toString(c.kind);
  if (c.vgn) j["vgn_detector"] = vgnJson(*c.vgn);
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
    if (params.contains(ptr) && built.contains(ptr) && params.at(ptr) != built.at(ptr))
      throw OverrideError("params." + f.path, "params." + f.path + " is " + f.reason);
  }
}

// params read over the configs with io's strict reader ("params.<path>" in its errors), each
// struct validated as it is read.
void applyParams(const nlohmann::json& params, PolicyConfigs& c) {
  nlohmann::json policy_params = params;
  for (const char* key : {"grasp_detector", "detector", "vgn_detector"}) policy_params.erase(key);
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

// params.detector over the spec's.
GraspDetectorKind detectorOf(const EpisodeSpec& spec, const nlohmann::json& params) {
  const auto it = params.find("detector");
  if (it == params.end()) return spec.detector;
  if (!it->is_string()) throw OverrideError("params.detector", "params.detector must be a string");
  try {
    return graspDetectorFromString(it->get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw OverrideError("params.detector", std::string("params.detector: ") + e.what());
  }
}

// The learnt detector filters as the geometric one: same gripper, q_th and admissibility rules.
core::VgnGraspDetectorConfig vgnFromGeometric(const core::AntipodalGraspDetectorConfig& g) {
  core::VgnGraspDetectorConfig v;
  v.gripper = g.gripper;
  v.postprocess.quality_threshold = g.quality_threshold;
  v.min_height_above_origin_m = g.min_height_above_origin_m;
  v.max_approach_up_z = g.max_approach_up_z;
  v.reject_top_grasps = g.reject_top_grasps;
  v.top_grasp_min_down_z = g.top_grasp_min_down_z;
  v.filter_points = g.filter_points;
  v.table_check = g.table_check;
  v.table_clearance_m = g.table_clearance_m;
  return v;
}

// VGN's devel branch, which the authors install: Gaussian sigma 1, every local maximum of a size-3
// window above q_th, no width filter, and the policy's filters after the selection.
void useReferencePostprocess(core::VgnGraspDetectorConfig& v) {
  v.postprocess.quality_sigma_voxels = 1.0;
  v.postprocess.nms_window_voxels = 3;
  v.postprocess.min_width_voxels = 0.0;
  v.postprocess.max_width_voxels = static_cast<double>(core::kVgnResolution);
  v.filter_before_selection = false;
}

std::string stringField(const nlohmann::json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) return {};
  if (!it->is_string()) throw OverrideError(path, path + " must be a string");
  return it->get<std::string>();
}

// params.vgn_detector read over `v`: weights and weights_digest as strings, network and the rest
// by io's strict readers. Returns {weights, weights_digest} as given ("" when left out).
std::pair<std::string, std::string> readVgnParams(const nlohmann::json& params, VgnChoice& v) {
  const std::string ctx = "params.vgn_detector";
  if (!params.is_object()) throw OverrideError(ctx, ctx + " must be an object");
  nlohmann::json rest = params;
  auto given = std::make_pair(stringField(params, "weights", ctx + ".weights"),
                              stringField(params, "weights_digest", ctx + ".weights_digest"));
  for (const char* key : {"weights", "weights_digest", "network"}) rest.erase(key);
  try {
    if (const auto it = params.find("network"); it != params.end())
      io::fromJson(*it, v.network, ctx + ".network");
    io::fromJson(rest, v.config, ctx);
  } catch (const std::invalid_argument& e) {
    throw OverrideError::fromReader(e.what(), ctx);
  }
  if (v.network.num_threads != 1)
    throw OverrideError(ctx + ".network.num_threads",
                        ctx + ".network.num_threads is " + kFixedForSeed);
  return given;
}

int tsdfResolutionOf(const PolicyConfig& c) {
  return std::visit([](const auto& p) { return p.perception.tsdf.resolution; }, c);
}

// The learnt detector's choice: derived from the geometric config, params.vgn_detector over it,
// the weights resolved and loaded (shared). Errors name the params field.
VgnChoice vgnChoiceOf(const PolicyConfigs& c, const nlohmann::json* params,
                      const std::filesystem::path& models_dir) {
  const std::string ctx = "params.vgn_detector";
  VgnChoice v;
  v.config = vgnFromGeometric(c.detector);
  if (c.setup.vgn_reference_postprocess) useReferencePostprocess(v.config);
  v.network.num_threads = 1;
  std::pair<std::string, std::string> given;
  if (params) given = readVgnParams(*params, v);
  if (const auto e = v.config.validate(); !e.empty()) throw OverrideError(ctx, ctx + ": " + e);
  if (tsdfResolutionOf(c.policy) != core::kVgnResolution)
    throw OverrideError("params.perception.tsdf.resolution",
                        "params.perception.tsdf.resolution must be 40 with detector vgn (the "
                        "network's grid)");
  try {
    v.weights = resolveVgnWeightsPath(given.first, models_dir);
    v.loaded = sharedVgnNetwork(v.weights, v.network);
  } catch (const std::exception& e) {
    throw OverrideError(ctx + ".weights", ctx + ".weights: " + e.what());
  }
  if (!given.second.empty() && given.second != v.loaded.digest)
    throw OverrideError(ctx + ".weights_digest", ctx + ".weights_digest is " + given.second +
                                                     " but " + v.weights.string() +
                                                     " has digest " + v.loaded.digest);
  return v;
}

PolicyConfigs configsFor(const EpisodeSpec& spec, const nlohmann::json& params,
                         const std::filesystem::path& models_dir) {
  PolicyConfigs c = specConfigs(spec, resolvedSetup(spec));
  const bool none = params.is_null() || (params.is_object() && params.empty());
  if (!none && !params.is_object()) throw OverrideError("params", "params must be an object");
  c.kind = none ? spec.detector : detectorOf(spec, params);
  if (!none) {
    rejectFixed(spec.policy, params, configJson(c));
    applyParams(params, c);
  }
  const auto vgn_params = none ? params.end() : params.find("vgn_detector");
  const bool has_vgn_params = !none && vgn_params != params.end();
  if (c.kind == GraspDetectorKind::Vgn)
    c.vgn = vgnChoiceOf(c, has_vgn_params ? &*vgn_params : nullptr, models_dir);
  else if (has_vgn_params)
    throw OverrideError("params.vgn_detector",
                        "params.vgn_detector applies only with detector vgn (params.detector)");
  return c;
}

int maxViewsOf(const PolicyConfig& c) {
  return std::visit([](const auto& p) { return p.max_views; }, c);
}

}  // namespace

std::vector<FixedSetting> fixedPolicySettings(const std::string& policy) {
  const std::string& same_seed = kFixedForSeed;
  std::vector<FixedSetting> fixed{{"astar.max_time_per_goal_s", same_seed},
                                  {"vgn_detector.network.num_threads", same_seed}};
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
  return defaultPolicyConfig(spec, config);
}

nlohmann::json defaultPolicyConfig(const EpisodeSpec& spec, const EpisodeRunnerConfig& config) {
  return policyConfigJson(spec, {}, config.models_dir);
}

nlohmann::json defaultVgnDetectorJson(const std::filesystem::path& models_dir) {
  nlohmann::json j = io::toJson(vgnFromGeometric(core::AntipodalGraspDetectorConfig{}));
  j["network"] = io::toJson(core::VgnNetworkConfig{});
  j["weights"] = (models_dir.empty() ? std::filesystem::path(kDefaultVgnWeights)
                                     : models_dir / kDefaultVgnWeights)
                     .string();
  j["weights_digest"] = "";
  return j;
}

nlohmann::json policyConfigJson(const EpisodeSpec& spec, const nlohmann::json& params,
                                const std::filesystem::path& models_dir) {
  return configJson(configsFor(spec, params, models_dir));
}

BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                       std::shared_ptr<const core::ReachabilitySource> reach,
                       std::shared_ptr<const core::GraspExecutability> exec,
                       const nlohmann::json& params, const std::filesystem::path& models_dir) {
  const PolicyConfigs c = configsFor(spec, params, models_dir);
  if (const auto e = c.detector.validate(); !e.empty())
    throw std::invalid_argument("grasp detector: " + e);
  std::shared_ptr<const core::GraspDetector> detector;
  if (c.vgn)
    detector = std::make_shared<const core::VgnGraspDetector>(c.vgn->loaded.network, c.vgn->config);
  else
    detector = std::make_shared<const core::AntipodalGraspDetector>(c.detector);
  BuiltPolicy built;
  built.config = configJson(c);
  built.max_views = maxViewsOf(c.policy);
  built.detector = c.kind;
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
