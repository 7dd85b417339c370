#include "apm/robot/reachability_cache.hpp"

namespace apm::robot {

ReachabilityCacheResult loadOrBuildReachabilityMap(const std::string& path, const TiagoModel& model,
                                                   const ReachabilityBuildConfig& config,
                                                   const ReachabilityProgress& progress) {
  ReachabilityCacheResult result;
  ReachabilityLoadResult loaded =
      loadReachabilityMap(path, ReachabilityGrids{config.left_grid, config.right_grid});
  if (loaded.ok()) {
    result.map = std::move(loaded.map);
    return result;
  }
  result.rebuilt = true;
  result.rebuild_reason = loaded.error;
  ReachabilityBuildResult built = buildReachabilityMap(model, config, progress);
  if (!built.ok()) {
    result.error = built.error;
    return result;
  }
  if (std::string err = saveReachabilityMap(built.map, path); !err.empty()) {
    result.error = "rebuilt the reachability map but could not save it: " + err;
    return result;
  }
  result.map = std::move(built.map);
  return result;
}

}  // namespace apm::robot
