#pragma once
// The robot model and the reachability map loaded from where DataPaths found them, and the
// episode runner over both. What happens when the map is missing is decided here, once.
#include <memory>
#include <ostream>
#include <string>

#include "apm/app/data_paths.hpp"
#include "apm/experiments/episode_runner.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::app {

// Throws std::runtime_error listing the places looked at when no URDF was found.
[[nodiscard]] std::shared_ptr<const robot::TiagoModel> loadRobotModel(const DataPaths& paths);

// Loads paths.map_file. A missing map is built into the writable cache (announced on `log`
// with the expected time and how to avoid it next time); when it cannot be written there, or a
// map found elsewhere is unusable, throws std::runtime_error with missingMapMessage. `map_flag`
// is the command's flag for a map file ("--reachability FILE"; empty if it has none).
[[nodiscard]] std::shared_ptr<const robot::ReachabilityMap> loadReachabilityMap(
    const DataPaths& paths, const robot::TiagoModel& model, std::ostream& log,
    const std::string& map_flag);

// config.models_dir, when empty, becomes paths.models_dir.
[[nodiscard]] std::shared_ptr<const experiments::EpisodeRunner> makeEpisodeRunner(
    const DataPaths& paths, std::ostream& log, const std::string& map_flag = {},
    experiments::EpisodeRunnerConfig config = {});

}  // namespace apm::app
