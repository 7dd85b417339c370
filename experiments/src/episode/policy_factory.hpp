#pragma once
// The policies a sweep names, built for one episode with the paper's defaults, the sweep's
// overrides and an episode's own overrides: "naive", "random", "breyer", "actpermoma",
// "actpermoma_ig_only", "actpermoma_no_weights". Every policy gets deterministic settings (no
// wall-clock A* budget, one IG thread: a sweep runs episodes in parallel on all cores; Random's
// seed derived from the episode's) so the same seed gives the same episode bit for bit; an
// override may not change them.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/core/grasp_executability.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/reachability_source.hpp"
#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/episode_runner.hpp"

namespace apm::experiments {

struct BuiltPolicy {
  std::unique_ptr<core::Policy> policy;
  nlohmann::json config;  // the policy's full configuration as it runs
  int max_views = 30;     // its view budget (the runner's unless params set it)
};

// The policy's configuration JSON as makePolicy builds it (policy config, "grasp_detector": the
// detector's): defaults, max_views, the deterministic settings, the spec's overrides, then
// `params` read over it (nested as that JSON, fields left out keep their value). Throws
// OverrideError naming "params.<path>" for a params field that is unknown, of the wrong type,
// fixed (fixedPolicyFields) or out of the config's validate(); std::invalid_argument for an
// unknown policy or a spec override out of range.
[[nodiscard]] nlohmann::json policyConfigJson(const EpisodeSpec& spec, int max_views,
                                              const nlohmann::json& params = {});

// The same, with the policy built. exec: the executability port ActPerMoMa checks its grasps with
// (null: none).
[[nodiscard]] BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                                     std::shared_ptr<const core::ReachabilitySource> reach,
                                     int max_views,
                                     std::shared_ptr<const core::GraspExecutability> exec = nullptr,
                                     const nlohmann::json& params = {});

}  // namespace apm::experiments
