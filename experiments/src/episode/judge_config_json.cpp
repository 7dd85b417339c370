#include "apm/experiments/judge_config_json.hpp"

#include "episode_config_json.hpp"
#include "sim_robot.hpp"

namespace apm::experiments {

nlohmann::json judgeConfigJson() { return toJson(SimRobotConfig{}.grasp.judge); }

}  // namespace apm::experiments
