#pragma once
// Builds the reachability map as Jauhri et al. do: uniform joint samples within the limits
// (torso and the 7 arm joints), FK to the grasping frame in base_footprint, binning, and per cell
// the maximum Yoshikawa manipulability sqrt(det(J J^T)) (6x8 Jacobian) and the visit count.
// Cells at or below the floor or inside the robot's fixed body are dropped.
//
// Instead of the reference's 1.28e9 GPU samples, a second phase fills the sampling gaps: empty
// 6D neighbours of occupied cells are tried with IK to the cell centre (seeded, loose tolerance
// of one cell), which reaches the cells that uniform sampling hits only rarely.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct ReachabilityBuildConfig {
  std::uint64_t seed = 1;
  int threads = 2;                      // the target machine has 2 cores
  std::uint64_t max_samples_per_arm = 2'000'000'000ULL;  // sampling stops at this or the budget
  double sampling_budget_s_per_arm = 90.0;
  double ik_fill_budget_s_per_arm = 30.0;  // 0 disables the IK gap filling
  int ik_fill_rounds = 2;                  // newly filled cells seed the next round
  // The bins; the reference grids by default (coarser ones make quick maps for tests).
  ReachabilityGridSpec left_grid = ReachabilityGridSpec::forArm(Arm::Left);
  ReachabilityGridSpec right_grid = ReachabilityGridSpec::forArm(Arm::Right);
  // Links whose URDF collision shapes make up the fixed body (cells inside are dropped).
  std::vector<std::string> body_links{"base_link", "torso_fixed_link"};
  [[nodiscard]] std::string validate() const;
};

// Progress callback: (arm, phase "sampling"/"ik-fill", fraction done 0..1).
using ReachabilityProgress = std::function<void(Arm, const char*, double)>;

struct ReachabilityBuildResult {
  ReachabilityMap map;
  std::string error;  // empty on success
  [[nodiscard]] bool ok() const { return error.empty(); }
};

ReachabilityBuildResult buildReachabilityMap(const TiagoModel& model,
                                             const ReachabilityBuildConfig& config = {},
                                             const ReachabilityProgress& progress = {});

}  // namespace apm::robot
