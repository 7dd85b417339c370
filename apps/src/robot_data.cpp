#include "apm/app/robot_data.hpp"

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "apm/robot/reachability_cache.hpp"

namespace apm::app {
namespace fs = std::filesystem;

namespace {

// Creates the folder if needed; false when it cannot be created or written.
bool writableFolder(const fs::path& dir, std::string& why) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    why = "cannot create " + dir.string() + ": " + ec.message();
    return false;
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    why = "cannot write " + dir.string() + ": " + std::error_code(errno, std::generic_category()).message();
    return false;
  }
  return true;
}

// One line per arm and phase at each quarter: enough to see it move, not a wall of text.
robot::ReachabilityProgress quarterlyProgress(std::ostream& log) {
  return [&log, last = -1, phase_seen = std::string()](robot::Arm arm, const char* phase,
                                                       double fraction) mutable {
    const std::string key = std::string(robot::armName(arm)) + " arm " + phase;
    const int quarter = static_cast<int>(fraction * 4.0);
    if (key == phase_seen && quarter <= last) return;
    phase_seen = key;
    last = quarter;
    log << "  " << key << " " << quarter * 25 << "%\n" << std::flush;
  };
}

}  // namespace

std::shared_ptr<const robot::TiagoModel> loadRobotModel(const DataPaths& paths) {
  if (!paths.robot_dir.found()) {
    std::string looked;
    for (const fs::path& p : paths.robot_candidates) looked.append("\n    ").append(p.string());
    throw std::runtime_error(std::string("robot description: no ") + kUrdfFileName +
                             " found; looked at:" + (looked.empty() ? std::string(" nowhere") : looked) +
                             "\n  set APM_DATA_DIR to a folder holding robot/" + kUrdfFileName);
  }
  robot::TiagoModelConfig config;
  config.urdf_path = paths.urdfFile().string();
  auto loaded = robot::TiagoModel::load(config);
  if (!loaded.ok()) throw std::runtime_error("robot model: " + loaded.error);
  return loaded.model;
}

std::shared_ptr<const robot::ReachabilityMap> loadReachabilityMap(const DataPaths& paths,
                                                                  const robot::TiagoModel& model,
                                                                  std::ostream& log,
                                                                  const std::string& map_flag) {
  if (!paths.map_file.found())
    throw std::runtime_error(missingMapMessage(
        paths, "none found and no writable cache to build one into (set APM_CACHE_DIR)", map_flag));
  const fs::path& file = paths.map_file.path;
  if (paths.map_exists) {
    auto loaded = robot::loadReachabilityMap(file.string());
    if (loaded.ok()) return std::make_shared<const robot::ReachabilityMap>(std::move(loaded.map));
    // A map in someone's data folder or install is theirs to replace: rebuilding past it would
    // cost minutes on every run, since it is found first again next time.
    if (paths.map_file.source != DataSource::Flag && file.parent_path() != paths.cache_dir.path)
      throw std::runtime_error(missingMapMessage(paths, file.string() + " is unusable: " + loaded.error, map_flag));
    log << "reachability map " << file.string() << " is unusable (" << loaded.error << ")\n";
  }
  // A first run is expected to work, so a missing map is built (once: it is saved where every
  // later run from anywhere finds it), said loudly with the way to skip the wait. Without a
  // writable place the build would be lost after minutes, so that fails at once instead.
  std::string why;
  if (!writableFolder(file.parent_path().empty() ? fs::path(".") : file.parent_path(), why))
    throw std::runtime_error(missingMapMessage(paths, "not found, and " + why, map_flag));
  log << missingMapMessage(paths, paths.map_exists ? "rebuilding it" : "not found", map_flag)
      << "\nbuilding it now into " << file.string() << " (about " << expectedMapBuildMinutes()
      << " min; later runs load it from there) ...\n"
      << std::flush;
  auto built = robot::loadOrBuildReachabilityMap(file.string(), model, {}, quarterlyProgress(log));
  if (!built.ok()) throw std::runtime_error("reachability map: " + built.error);
  log << "reachability map saved to " << file.string() << "\n";
  return std::make_shared<const robot::ReachabilityMap>(std::move(built.map));
}

std::shared_ptr<const experiments::EpisodeRunner> makeEpisodeRunner(
    const DataPaths& paths, std::ostream& log, const std::string& map_flag,
    experiments::EpisodeRunnerConfig config) {
  auto model = loadRobotModel(paths);
  auto map = loadReachabilityMap(paths, *model, log, map_flag);
  if (config.models_dir.empty()) config.models_dir = paths.models_dir.path;
  return std::make_shared<const experiments::EpisodeRunner>(std::move(model), std::move(map), config);
}

}  // namespace apm::app
