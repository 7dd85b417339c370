#pragma once
// The parameters a server request may set on a simulated episode (params, judge), each with its
// default read from the config struct it lands in, its range (the bounds the policy factory and
// the policies' validators enforce: tests/apps/test_sim_defaults.cpp probes each bound against
// them), unit and meaning; and the reading of a request's overrides against this table.
//
// A policy parameter reaches the episode through the spec's PolicyOverrides (the sweep's Table I
// knobs), the only per-episode seam the episode runner has; the judge runs with its fixed
// configuration, listed but not settable.
#include <string>

#include <nlohmann/json.hpp>

#include "apm/experiments/episode_result.hpp"

namespace apm::app {

// {"policies": {name: {"params": [parameter]}}, "criteria": [...], "judge": {"params": [],
// "config": the judge's configuration as every episode runs it}} (see EpisodeBackend::defaults).
[[nodiscard]] nlohmann::json simParameterDefaults();

// The overrides a request's params give the policy. Throws server::ApiError: 400 naming
// "params.<path>" for a field the policy does not have or of the wrong type, 422 naming it for a
// value out of range.
[[nodiscard]] experiments::PolicyOverrides policyOverridesFromParams(const std::string& policy,
                                                                     const nlohmann::json& params);

// Checks a request's judge overrides: 422 naming "judge.<path>" for a judge parameter (fixed in
// the simulator), 400 naming it for an unknown one.
void checkJudgeParams(const nlohmann::json& judge);

}  // namespace apm::app
