#pragma once
// The success judge's configuration as every simulated episode runs it, as JSON (the Bullet
// judge behind the physical criterion: gripper sweep, closing force, lift; and the reference
// criterion's minimum finger opening), for a server to list beside the parameters it may set.
#include <nlohmann/json.hpp>

namespace apm::experiments {

[[nodiscard]] nlohmann::json judgeConfigJson();

}  // namespace apm::experiments
