#pragma once
// The policies a sweep names, built for one episode with the paper's defaults, the sweep's
// overrides and an episode's own overrides: "naive", "random", "breyer", "actpermoma",
// "actpermoma_ig_only", "actpermoma_no_weights". Every policy gets deterministic settings (no
// wall-clock A* budget, one IG thread: a sweep runs episodes in parallel on all cores; Random's
// seed derived from the episode's; the learnt detector's network on one thread) so the same seed
// gives the same episode bit for bit; an override may not change them.
//
// The grasp detector: params.detector ("geometric", "vgn"), else the spec's. The geometric one
// runs the "grasp_detector" config. The learnt one (VGN) takes its gripper, q_th and filters from
// that config (so both filter alike and the q_th override applies to either), then
// params.vgn_detector over them: VgnGraspDetectorConfig's fields, "network" (num_threads fixed at
// 1, kernel), "weights" (a weights file: absolute, or relative to models_dir, then to the working
// directory; left out: the shipped vgn/actpermoma_vgn.vgnw under models_dir) and
// "weights_digest" (if given, must be the file's). The config stores the resolved path, the
// file's digest (SHA-256, as sha256sum prints it) and the kernel the network runs.
#include <filesystem>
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
  int max_views = 30;     // its view budget (the setup's unless params set it)
  GraspDetectorKind detector = GraspDetectorKind::Geometric;  // the one it runs
};

// The policy's configuration JSON as makePolicy builds it (policy config, "grasp_detector": the
// geometric detector's, "detector": the one that runs, "vgn_detector": the learnt one's when it
// runs): defaults, the spec's setup (episode_setup.hpp: view budget, grasp rule, executability
// check, the learnt detector's post-processing), the deterministic settings, the spec's
// overrides, then `params`
// read over it (nested as that JSON, fields left out keep their value). Throws OverrideError
// naming "params.<path>" for a params field that is unknown, of the wrong type, fixed
// (fixedPolicyFields) or out of the config's validate(), a weights file that is missing or
// broken ("params.vgn_detector.weights"); std::invalid_argument for an unknown policy or a spec
// override out of range. With detector vgn it loads the network (shared, see
// vgn_network_cache.hpp).
[[nodiscard]] nlohmann::json policyConfigJson(const EpisodeSpec& spec,
                                              const nlohmann::json& params = {},
                                              const std::filesystem::path& models_dir = {});

// The same, with the policy built. exec: the executability port ActPerMoMa checks its grasps with
// (null: none).
[[nodiscard]] BuiltPolicy makePolicy(const EpisodeSpec& spec, const core::Aabb& rough_target_W,
                                     std::shared_ptr<const core::ReachabilitySource> reach,
                                     std::shared_ptr<const core::GraspExecutability> exec = nullptr,
                                     const nlohmann::json& params = {},
                                     const std::filesystem::path& models_dir = {});

}  // namespace apm::experiments
