#pragma once
// The command line of actpermoma-vgn-data.
#include <optional>
#include <string>
#include <vector>

#include "apm/experiments/vgn_data_run.hpp"

namespace apm::experiments {

[[nodiscard]] std::string vgnDataUsage();

// nullopt for --help; otherwise the run. Throws std::invalid_argument naming the option for an
// unknown option, a missing or malformed value, or a missing --out / --scenes.
[[nodiscard]] std::optional<VgnRunConfig> parseVgnDataArgs(const std::vector<std::string>& args);

}  // namespace apm::experiments
