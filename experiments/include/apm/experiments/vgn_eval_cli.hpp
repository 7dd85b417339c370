#pragma once
// The command line of actpermoma-vgn-eval.
#include <optional>
#include <string>
#include <vector>

#include "apm/experiments/vgn_eval_config.hpp"

namespace apm::experiments {

[[nodiscard]] std::string vgnEvalUsage();

// nullopt for --help; otherwise the evaluation. Throws std::invalid_argument naming the option
// for an unknown option, a missing or malformed value, a missing --out, or a missing --weights
// when the vgn detector is chosen.
[[nodiscard]] std::optional<VgnEvalConfig> parseVgnEvalArgs(const std::vector<std::string>& args);

}  // namespace apm::experiments
