#pragma once
// The grasp judge's configuration as JSON, every field, for whatever stores what shaped a result
// (episode records, the VGN data manifest). Write-only.
#include <nlohmann/json.hpp>

#include "apm/sim/grasp_judge.hpp"

namespace apm::sim {

[[nodiscard]] nlohmann::json toJson(const GraspJudgeConfig& c);

}  // namespace apm::sim
