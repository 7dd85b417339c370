#pragma once
// The server's and the sweeps' way to get the reachability map: load the cache file, and when it
// is missing, unreadable, corrupted or built for other grids, say why, rebuild and rewrite it.
#include <string>

#include "apm/robot/reachability_builder.hpp"
#include "apm/robot/reachability_io.hpp"

namespace apm::robot {

struct ReachabilityCacheResult {
  ReachabilityMap map;
  bool rebuilt = false;
  std::string rebuild_reason;  // the load error that caused the rebuild
  std::string error;           // empty on success (rebuild or save failures)
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// The file must match config's grids; a rebuilt map is saved to path.
ReachabilityCacheResult loadOrBuildReachabilityMap(const std::string& path, const TiagoModel& model,
                                                   const ReachabilityBuildConfig& config = {},
                                                   const ReachabilityProgress& progress = {});

}  // namespace apm::robot
