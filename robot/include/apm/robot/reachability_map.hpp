#pragma once
// The 6D reachability map of each TIAGo++ arm, stored sparsely with constant-time lookup.
//
// Layout per arm: a dense voxel -> block index (one int32 per 5 cm voxel, -1 when the voxel has no
// reachable orientation), and per occupied voxel a bitmap over its orientation bins with per-word
// prefix counts, so a cell's slot in the packed cell array is one popcount away. Cells hold the
// maximum Yoshikawa manipulability seen there and a (log-scale) visit count.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/pose2.hpp"
#include "apm/robot/reachability_grid.hpp"

namespace apm::robot {

// Two bytes per cell keep both arms' ~60 million cells under the 200 MB budget: 12 bits of
// manipulability (relative to the arm's scale; at least 1 for any visited cell, so reached cells
// never read as unreachable) and 4 bits of log2 visit count.
struct ReachabilityCell {
  std::uint16_t packed = 0;
  static constexpr std::uint16_t kMaxLevel = 4095;

  static ReachabilityCell make(std::uint16_t level, std::uint32_t visits);
  [[nodiscard]] std::uint16_t level() const { return static_cast<std::uint16_t>(packed >> 4); }
  // 0 for never visited, else k with 2^(k-1) <= visits < 2^k (15: at least 16384 visits).
  [[nodiscard]] int visitsLog2() const { return packed & 15; }
  [[nodiscard]] std::uint32_t visitsAtLeast() const {
    return visitsLog2() == 0 ? 0U : 1U << (visitsLog2() - 1);
  }
};

class ArmReachabilityMap {
 public:
  static constexpr int kMaxOrientationWords = 32;  // up to 2048 orientation bins
  struct Block {
    std::uint32_t first_cell = 0;                              // index into cells
    std::uint32_t reserved = 0;                                // explicit padding (file bytes)
    std::array<std::uint16_t, kMaxOrientationWords> prefix{};  // cells before word w
    std::array<std::uint64_t, kMaxOrientationWords> bits{};
  };

  ArmReachabilityMap() = default;
  ArmReachabilityMap(const ReachabilityGridSpec& spec, double manipulability_scale,
                     std::vector<std::int32_t> voxel_block, std::vector<Block> blocks,
                     std::vector<ReachabilityCell> cells);

  // Score of a grasping-frame pose in base_footprint: max manipulability, 0 when never reached or
  // outside the grid.
  [[nodiscard]] double manipulability(const Eigen::Isometry3d& T_B_G) const;
  // The same for a located cell (ReachabilityGridSpec::locate).
  [[nodiscard]] double manipulabilityAt(std::uint32_t voxel, std::uint32_t orientation) const;
  // The cell, nullptr when empty.
  [[nodiscard]] const ReachabilityCell* find(std::uint32_t voxel, std::uint32_t orientation) const;

  [[nodiscard]] const ReachabilityGridSpec& spec() const { return spec_; }
  [[nodiscard]] double manipulabilityScale() const { return manipulability_scale_; }
  [[nodiscard]] double toManipulability(std::uint16_t level) const {
    return manipulability_scale_ * static_cast<double>(level) / ReachabilityCell::kMaxLevel;
  }
  [[nodiscard]] std::size_t cellCount() const { return cells_.size(); }
  [[nodiscard]] std::size_t memoryBytes() const;
  [[nodiscard]] const std::vector<std::int32_t>& voxelBlocks() const { return voxel_block_; }
  [[nodiscard]] const std::vector<Block>& blocks() const { return blocks_; }
  [[nodiscard]] const std::vector<ReachabilityCell>& cells() const { return cells_; }
  // Consistency of the arrays (used after loading a file): empty when fine.
  [[nodiscard]] std::string validate() const;

 private:
  ReachabilityGridSpec spec_;
  double manipulability_scale_ = 0.0;
  std::vector<std::int32_t> voxel_block_;
  std::vector<Block> blocks_;
  std::vector<ReachabilityCell> cells_;
};

struct ReachabilityBuildInfo {
  std::array<std::uint64_t, 2> samples_per_arm{};  // left, right
  std::uint64_t ik_filled_cells = 0;
  double build_seconds = 0.0;
  std::uint64_t seed = 0;
};

class ReachabilityMap {
 public:
  ReachabilityMap() = default;
  ReachabilityMap(ArmReachabilityMap left, ArmReachabilityMap right, ReachabilityBuildInfo info)
      : arms_{std::move(left), std::move(right)}, info_(info) {}

  // R(grasp, base): the arm's score for grasp pose T_W_G with the base at `base`.
  [[nodiscard]] double query(Arm arm, const Eigen::Isometry3d& T_W_G,
                             const core::Pose2& base) const {
    return arm_(arm).manipulability(base.toIsometry().inverse() * T_W_G);
  }
  // Best over both arms: max(query(Left, ...), query(Right, ...)), with the shared work once.
  [[nodiscard]] double queryBest(const Eigen::Isometry3d& T_W_G, const core::Pose2& base) const;

  [[nodiscard]] const ArmReachabilityMap& arm(Arm a) const { return arm_(a); }
  [[nodiscard]] const ReachabilityBuildInfo& info() const { return info_; }
  [[nodiscard]] std::size_t memoryBytes() const {
    return arms_[0].memoryBytes() + arms_[1].memoryBytes();
  }

 private:
  [[nodiscard]] const ArmReachabilityMap& arm_(Arm a) const {
    return arms_[static_cast<std::size_t>(a)];
  }
  std::array<ArmReachabilityMap, 2> arms_;
  ReachabilityBuildInfo info_;
};

}  // namespace apm::robot
