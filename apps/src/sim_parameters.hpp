#pragma once
// What a server request may set on a simulated episode (params, judge): every field of the
// policy's configuration and of the success judge's, nested as in the configuration JSON that
// GET /api/defaults lists in full. A table of parameters carries a range each (the bounds the
// policy factory, the runner and the configs' validators enforce: tests/apps/test_sim_defaults.cpp
// probes each bound against them), its unit and meaning; a field outside the table is checked by
// its config's own validation when the episode opens. The settings that keep episodes
// deterministic are listed as fixed.
//
// The sweep's knobs (quality threshold, stable window, IG weight, momentum) reach the episode
// through the spec's PolicyOverrides, as a sweep sets them, so a REST episode with one of them is
// the episode run() gives for that spec; every other field through EpisodeConfigOverrides.
#include <string>

#include <nlohmann/json.hpp>

#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/episode_runner.hpp"

namespace apm::app {

// {"policies": {name: {"config": the full configuration as the server's default episode runs it
// (its preset, a simple scene), "params": [parameter], "fixed": [{path, reason}]}}, "criteria":
// [...], "detectors": [...], "presets": [{name, description, setups: {scene kind: setup}}],
// "default_sweep_presets", "grasp_rules", "baseline_arms": [{name, description}], "judge":
// {"config", "params", "description"}, "description"} (see EpisodeBackend::defaults).
[[nodiscard]] nlohmann::json simParameterDefaults();

// A request's overrides, split by the way they reach the episode.
struct SimOverrides {
  experiments::PolicyOverrides knobs;        // the sweep's knobs, for the spec
  experiments::EpisodeConfigOverrides config;  // the rest of params, and judge
};

// Reads a request's params and judge against the policy's and the judge's configuration and the
// table. Throws server::ApiError: 400 naming "params.<path>" / "judge.<path>" for a field the
// configuration does not have or of the wrong type, 422 naming it for a table value out of range.
// Fixed settings and values the configs' validation refuses are the runner's to refuse
// (experiments::OverrideError, 422 naming the field).
[[nodiscard]] SimOverrides simOverridesFromRequest(const std::string& policy,
                                                   const nlohmann::json& params,
                                                   const nlohmann::json& judge);

}  // namespace apm::app
