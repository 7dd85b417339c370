#pragma once
// JSON form of EpisodeSpec and EpisodeResult, for logs, the server and hand-written plans.
// Reading is strict: unknown fields, wrong types, unknown policy/scene/outcome strings and missing
// required fields throw std::invalid_argument naming the field ("EpisodeResult.spec.seed: ...").
//
//   spec:   {"policy": "actpermoma", "scene_kind": "complex", "seed": 7,
//            "overrides": {"quality_threshold": 0.7, "stable_window": 5, "ig_weight": 3,
//                          "momentum": 0, "max_views": 40, "grasp_rule": "side_only",
//                          "baseline_arms": "ranked", "exec_check": true},
//            "criterion": "reference", "detector": "geometric", "preset": "reference"}
//            overrides, each of its fields, criterion, detector ("geometric", "vgn") and preset
//            ("reference", "robot") optional
//   setup:  {"grasp_rule": "any", "baseline_arms": "reference", "exec_check": false,
//            "max_views": 30, "top_grasps_dropped_in_detector": false,
//            "vgn_reference_postprocess": true}   (written only: the resolved setup, stored)
//   attempt: {"step": 9, "quality": 0.91, "reference": "success", "reference_detail": "...",
//             "physical": "slipped", "physical_detail": "..."}   every field required
//   result: {"spec": {...}, "outcome": "slipped", "detail": "...", "views": 12,
//            "base_distance_m": 3.1, "steps": 14, "attempts": [attempt, ...],
//            "plan_ms_mean": 80.5, "plan_ms_max": 120.0, "wall_s": 30.2, "config_json": "{...}"}
//            every field required
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/experiments/episode_result.hpp"

namespace apm::experiments {

[[nodiscard]] nlohmann::json toJson(const PolicyOverrides& overrides);
[[nodiscard]] nlohmann::json toJson(const EpisodeSpec& spec);
[[nodiscard]] nlohmann::json toJson(const EpisodeSetup& setup);
[[nodiscard]] nlohmann::json toJson(const GraspAttempt& attempt);
[[nodiscard]] nlohmann::json toJson(const std::vector<GraspAttempt>& attempts);
// Throws std::invalid_argument for a record validateEpisodeResult rejects (JSON has no NaN).
[[nodiscard]] nlohmann::json toJson(const EpisodeResult& result);

// `context` prefixes the field names in errors.
[[nodiscard]] PolicyOverrides policyOverridesFromJson(const nlohmann::json& j,
                                                      const std::string& context = "overrides");
[[nodiscard]] EpisodeSpec episodeSpecFromJson(const nlohmann::json& j,
                                              const std::string& context = "EpisodeSpec");
[[nodiscard]] std::vector<GraspAttempt> graspAttemptsFromJson(
    const nlohmann::json& j, const std::string& context = "attempts");
[[nodiscard]] EpisodeResult episodeResultFromJson(const nlohmann::json& j,
                                                  const std::string& context = "EpisodeResult");

}  // namespace apm::experiments
