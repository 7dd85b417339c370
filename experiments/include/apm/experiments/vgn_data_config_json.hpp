#pragma once
// The generator's whole configuration as JSON, for the manifest: a run resumes only into a
// directory whose manifest holds the same configuration.
#include <nlohmann/json.hpp>

#include "apm/experiments/vgn_data_config.hpp"

namespace apm::experiments {

[[nodiscard]] nlohmann::json toJson(const VgnDataConfig& config);

}  // namespace apm::experiments
