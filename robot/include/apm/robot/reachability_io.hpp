#pragma once
// The reachability map's cache file. Little-endian binary:
//   magic "APMREACH", u32 version, u32 arm count (2), ReachabilityBuildInfo fields (samples left,
//   right, IK-filled cells, build seconds, seed);
//   per arm: grid spec (resolution, min xyz, 3 position bins, 3 angle bins), manipulability scale,
//   voxel/block/cell counts, then the voxel index, blocks and cells;
//   u64 FNV-1a checksum of every byte before it.
// Loading checks magic, version, sizes, checksum, the arrays' consistency and, when given, that
// the grid matches the expected one: any mismatch is an error naming the cause, never a silent use.
#include <optional>
#include <string>
#include <string_view>

#include "apm/robot/reachability_map.hpp"

namespace apm::robot {

inline constexpr std::uint32_t kReachabilityFileVersion = 2;  // 2: per-arm sample counts

// Empty string on success, otherwise why the file could not be written.
std::string saveReachabilityMap(const ReachabilityMap& map, const std::string& path);

struct ReachabilityLoadResult {
  ReachabilityMap map;
  std::string error;  // empty on success
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// The grids a file must have been built on (default: the reference grids).
struct ReachabilityGrids {
  ReachabilityGridSpec left = ReachabilityGridSpec::forArm(Arm::Left);
  ReachabilityGridSpec right = ReachabilityGridSpec::forArm(Arm::Right);
};

// expected: a file built on other grids is rejected as such; std::nullopt accepts any grid.
ReachabilityLoadResult loadReachabilityMap(
    const std::string& path, const std::optional<ReachabilityGrids>& expected = ReachabilityGrids{});
// The same for a file's bytes already read; `source` names them in the error.
ReachabilityLoadResult readReachabilityMap(
    std::string_view bytes, const std::string& source,
    const std::optional<ReachabilityGrids>& expected = ReachabilityGrids{});

}  // namespace apm::robot
