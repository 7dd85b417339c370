#pragma once
// Agreement of a reachability map with IK: over random grasp poses in the arm's grid (uniform
// position above the floor, uniform rotation), how often cells scored high are IK-solvable and
// how often cells scored zero are not.
#include <cstdint>

#include "apm/core/random.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/robot/reachability_map.hpp"

namespace apm::robot {

struct ReachabilityQualityConfig {
  int poses = 2000;
  // "High" cells: manipulability at least this fraction of the arm's median non-zero cell score.
  double high_fraction_of_median = 1.0;
  IkConfig ik;  // default tolerances 1 mm / 0.01 rad
};

struct ReachabilityQuality {
  int high = 0, high_ik_ok = 0;    // poses whose cell scored high; of those, IK-solvable
  int low = 0, low_ik_ok = 0;      // non-zero but below high
  int zero = 0, zero_ik_fail = 0;  // poses whose cell is empty; of those, IK failed
  [[nodiscard]] double highSolvableRate() const { return high ? double(high_ik_ok) / high : 0.0; }
  [[nodiscard]] double zeroUnsolvableRate() const { return zero ? double(zero_ik_fail) / zero : 0.0; }
};

// Median of the non-zero cell manipulabilities of an arm's map.
double medianCellManipulability(const ArmReachabilityMap& map);

ReachabilityQuality checkReachabilityAgainstIk(const TiagoModel& model, const ReachabilityMap& map,
                                               Arm arm, core::Rng& rng,
                                               const ReachabilityQualityConfig& config = {});

}  // namespace apm::robot
