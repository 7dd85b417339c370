#pragma once
// The success judge's configuration as every simulated episode runs it, as JSON (the Bullet
// judge behind the physical criterion: gripper sweep, closing force, lift; and the reference
// criterion's minimum finger opening), for a server to list beside the parameters it may set;
// and its strict reader, for an episode's judge overrides.
#include <string>

#include <nlohmann/json.hpp>

#include "apm/sim/grasp_judge.hpp"

namespace apm::experiments {

[[nodiscard]] nlohmann::json judgeConfigJson();

// Reads the fields present in `j` over `out` (fields left out keep its values; the names are
// judgeConfigJson()'s), then validates. Throws std::runtime_error naming "<context>.<field>" for
// an unknown field, a wrong type or a value GraspJudgeConfig::validate() refuses; `out` is
// assigned only when all of it read and validated.
void fromJson(const nlohmann::json& j, sim::GraspJudgeConfig& out, const std::string& context);

}  // namespace apm::experiments
