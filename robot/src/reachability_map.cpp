#include "apm/robot/reachability_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace apm::robot {

ReachabilityCell ReachabilityCell::make(std::uint16_t level, std::uint32_t visits) {
  int log2 = 0;
  while (log2 < 15 && (visits >> log2) != 0) ++log2;
  ReachabilityCell c;
  c.packed = static_cast<std::uint16_t>((std::min(level, kMaxLevel) << 4) | log2);
  return c;
}

ArmReachabilityMap::ArmReachabilityMap(const ReachabilityGridSpec& spec, double manipulability_scale,
                                       std::vector<std::int32_t> voxel_block,
                                       std::vector<Block> blocks,
                                       std::vector<ReachabilityCell> cells)
    : spec_(spec),
      manipulability_scale_(manipulability_scale),
      voxel_block_(std::move(voxel_block)),
      blocks_(std::move(blocks)),
      cells_(std::move(cells)) {}

const ReachabilityCell* ArmReachabilityMap::find(std::uint32_t voxel,
                                                 std::uint32_t orientation) const {
  if (voxel >= voxel_block_.size()) return nullptr;
  const std::int32_t b = voxel_block_[voxel];
  if (b < 0) return nullptr;
  const Block& block = blocks_[static_cast<std::size_t>(b)];
  const std::uint32_t word = orientation >> 6;
  const std::uint64_t bit = std::uint64_t{1} << (orientation & 63U);
  if (word >= static_cast<std::uint32_t>(kMaxOrientationWords) || (block.bits[word] & bit) == 0)
    return nullptr;
  const auto rank = static_cast<std::uint32_t>(std::popcount(block.bits[word] & (bit - 1)));
  return &cells_[block.first_cell + block.prefix[word] + rank];
}

double ArmReachabilityMap::manipulability(const Eigen::Isometry3d& T_B_G) const {
  std::uint32_t voxel = 0, orientation = 0;
  return spec_.locate(T_B_G, voxel, orientation) ? manipulabilityAt(voxel, orientation) : 0.0;
}

std::size_t ArmReachabilityMap::memoryBytes() const {
  return voxel_block_.size() * sizeof(std::int32_t) + blocks_.size() * sizeof(Block) +
         cells_.size() * sizeof(ReachabilityCell);
}

std::string ArmReachabilityMap::validate() const {
  if (std::string err = spec_.validate(); !err.empty()) return "grid: " + err;
  if (spec_.orientationCount() > 64U * kMaxOrientationWords) return "too many orientation bins";
  if (voxel_block_.size() != spec_.voxelCount()) return "voxel index size does not match the grid";
  if (!(manipulability_scale_ >= 0.0)) return "negative manipulability scale";
  std::vector<bool> used(blocks_.size(), false);
  for (std::int32_t b : voxel_block_) {
    if (b < -1 || b >= static_cast<std::int64_t>(blocks_.size())) return "block index out of range";
    if (b >= 0) {
      if (used[static_cast<std::size_t>(b)]) return "block referenced twice";
      used[static_cast<std::size_t>(b)] = true;
    }
  }
  const std::uint32_t words = (spec_.orientationCount() + 63) / 64;
  for (const Block& block : blocks_) {
    std::uint32_t count = 0;
    for (std::uint32_t w = 0; w < static_cast<std::uint32_t>(kMaxOrientationWords); ++w) {
      if (w >= words && block.bits[w] != 0) return "bits set beyond the orientation bins";
      if (block.prefix[w] != count) return "inconsistent prefix counts";
      count += static_cast<std::uint32_t>(std::popcount(block.bits[w]));
    }
    if (static_cast<std::uint64_t>(block.first_cell) + count > cells_.size())
      return "block cells beyond the cell array";
  }
  return {};
}

namespace {

// ReachabilityGridSpec::locate split in two, the same arithmetic: the voxel of a position...
bool voxelOf(const ReachabilityGridSpec& spec, const Eigen::Vector3d& p_B, std::uint32_t& voxel) {
  const Eigen::Vector3d rel = (p_B - spec.min_m) / spec.position_resolution_m;
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(rel[a]);
    if (!(f >= 0.0 && f < spec.position_bins[static_cast<std::size_t>(a)])) return false;
    idx[a] = static_cast<int>(f);
  }
  voxel = static_cast<std::uint32_t>((idx[0] * spec.position_bins[1] + idx[1]) * spec.position_bins[2] +
                                     idx[2]);
  return true;
}

int angleBin(double angle, double lo, double hi, int bins, bool wraps) {
  const int b = static_cast<int>(std::floor((angle - lo) / (hi - lo) * bins));
  if (wraps) return ((b % bins) + bins) % bins;
  return std::clamp(b, 0, bins - 1);
}

// ... and the orientation bin of a rotation.
std::uint32_t orientationOf(const ReachabilityGridSpec& spec, const Eigen::Matrix3d& R_B_G) {
  constexpr double kPi = std::numbers::pi;
  const Eigen::Vector3d e = eulerXyzFromRotation(R_B_G);
  const int ir = angleBin(e.x(), -kPi, kPi, spec.angle_bins[0], true);
  const int ip = angleBin(e.y(), -kPi / 2, kPi / 2, spec.angle_bins[1], false);
  const int iy = angleBin(e.z(), -kPi, kPi, spec.angle_bins[2], true);
  return static_cast<std::uint32_t>((ir * spec.angle_bins[1] + ip) * spec.angle_bins[2] + iy);
}

}  // namespace

double ArmReachabilityMap::manipulabilityAt(std::uint32_t voxel, std::uint32_t orientation) const {
  const ReachabilityCell* cell = find(voxel, orientation);
  return cell == nullptr ? 0.0 : toManipulability(cell->level());
}

double ReachabilityMap::queryBest(const Eigen::Isometry3d& T_W_G, const core::Pose2& base) const {
  // Both arms see the same pose in base_footprint, and (on equal angle bins) the same
  // orientation bin: the transform and its Euler angles once, and none outside both grids.
  const Eigen::Isometry3d T_B_G = base.toIsometry().inverse() * T_W_G;
  const ArmReachabilityMap& left = arm_(Arm::Left);
  const ArmReachabilityMap& right = arm_(Arm::Right);
  if (left.spec().angle_bins != right.spec().angle_bins)
    return std::max(left.manipulability(T_B_G), right.manipulability(T_B_G));
  std::uint32_t voxel_left = 0, voxel_right = 0;
  const bool in_left = voxelOf(left.spec(), T_B_G.translation(), voxel_left);
  const bool in_right = voxelOf(right.spec(), T_B_G.translation(), voxel_right);
  if (!in_left && !in_right) return 0.0;
  const std::uint32_t orientation = orientationOf(left.spec(), T_B_G.linear());
  return std::max(in_left ? left.manipulabilityAt(voxel_left, orientation) : 0.0,
                  in_right ? right.manipulabilityAt(voxel_right, orientation) : 0.0);
}

}  // namespace apm::robot
