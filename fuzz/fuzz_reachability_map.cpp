// Reachability map file: robot/'s reader (readReachabilityMap, which loadReachabilityMap runs on
// a file's bytes) on arbitrary bytes, on any grid. The file ends in a checksum of what comes
// before, which random bytes almost never match; so each input is read twice, as it is and with
// its last 8 bytes replaced by the right checksum, and the fuzzer reaches the arrays' checks.
// Invariants: a reader never throws nor reads out of bounds (the sanitizers' part); a map it
// accepts answers lookups of its cells and of poses inside and outside its grid.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "apm/robot/reachability_io.hpp"
#include "fuzz_check.hpp"

namespace {

using apm::robot::Arm;
using apm::robot::ArmReachabilityMap;

// The file format's checksum (reachability_io.hpp): FNV-1a over every byte before it.
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string withChecksum(std::string bytes) {
  if (bytes.size() < 8) return bytes;
  const std::uint64_t sum = fnv1a(std::string_view(bytes).substr(0, bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  return bytes;
}

// A bounded number of lookups: the first cells of the grid, and the centres of the first voxels.
void lookUp(const ArmReachabilityMap& arm) {
  const auto& spec = arm.spec();
  const std::uint32_t voxels = std::min<std::uint32_t>(spec.voxelCount(), 64);
  const std::uint32_t orientations = std::min<std::uint32_t>(spec.orientationCount(), 64);
  for (std::uint32_t v = 0; v < voxels; ++v) {
    for (std::uint32_t o = 0; o < orientations; ++o) {
      const double m = arm.manipulabilityAt(v, o);
      apm::fuzz::check(m >= 0.0, "a cell's manipulability is not negative");
    }
    (void)arm.manipulability(spec.cellCentre(v, 0));
  }
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1e9, -1e9, 1e9);
  apm::fuzz::check(arm.manipulability(far) == 0.0, "a pose outside the grid scores 0");
}

void read(const std::string& bytes) {
  for (const bool any_grid : {true, false}) {
    const auto result = any_grid
                            ? apm::robot::readReachabilityMap(bytes, "fuzz", std::nullopt)
                            : apm::robot::readReachabilityMap(bytes, "fuzz");
    if (!result.ok()) continue;
    apm::fuzz::check(result.map.arm(Arm::Left).validate().empty() &&
                         result.map.arm(Arm::Right).validate().empty(),
                     "an accepted map is consistent");
    lookUp(result.map.arm(Arm::Left));
    lookUp(result.map.arm(Arm::Right));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  read(withChecksum(bytes));
  return 0;
}
