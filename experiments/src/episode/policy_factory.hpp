#pragma once
// The policies a sweep names, built for one episode with the paper's defaults and the sweep's
// overrides: "naive", "random", "breyer", "actpermoma", "actpermoma_ig_only",
// "actpermoma_no_weights". Every policy gets deterministic settings (no wall-clock A* budget, one
// IG thread: a sweep runs episodes in parallel on all cores) so the same seed gives the same
// episode bit for bit.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/core/grasp_executability.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/reachability_source.hpp"
#include "apm/experiments/episode_result.hpp"

namespace apm::experiments {

struct BuiltPolicy {
  std::unique_ptr<core::Policy> policy;
  nlohmann::json config;  // the policy's full configuration as it runs
};

// Throws std::invalid_argument for an unknown name, an override the policy does not have, or an
// override out of range (the policy's own validation). exec: the executability port ActPerMoMa
// checks its grasps with (null: none).
[[nodiscard]] BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                                     std::shared_ptr<const core::ReachabilitySource> reach,
                                     int max_views,
                                     std::shared_ptr<const core::GraspExecutability> exec = nullptr);

}  // namespace apm::experiments
