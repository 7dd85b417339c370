#include "apm/robot/reachability_quality.hpp"

#include <array>

namespace apm::robot {

double medianCellManipulability(const ArmReachabilityMap& map) {
  std::array<std::uint64_t, ReachabilityCell::kMaxLevel + 1> histogram{};
  std::uint64_t n = 0;
  for (const ReachabilityCell& c : map.cells())
    if (c.level() > 0) {
      ++histogram[c.level()];
      ++n;
    }
  std::uint64_t seen = 0;
  for (std::size_t q = 1; q < histogram.size(); ++q) {
    seen += histogram[q];
    if (2 * seen >= n && n > 0) return map.toManipulability(static_cast<std::uint16_t>(q));
  }
  return 0.0;
}

ReachabilityQuality checkReachabilityAgainstIk(const TiagoModel& model, const ReachabilityMap& map,
                                               Arm arm, core::Rng& rng,
                                               const ReachabilityQualityConfig& config) {
  ReachabilityQuality q;
  const ArmReachabilityMap& arm_map = map.arm(arm);
  const ReachabilityGridSpec& spec = arm_map.spec();
  const double high = config.high_fraction_of_median * medianCellManipulability(arm_map);
  const KinematicChain& chain = model.armChain(arm);
  const IkSolver solver(chain, config.ik);
  const Eigen::Vector3d extent =
      spec.position_resolution_m *
      Eigen::Vector3d(spec.position_bins[0], spec.position_bins[1], spec.position_bins[2]);
  for (int k = 0; k < config.poses; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    do {
      for (int a = 0; a < 3; ++a) T.translation()[a] = spec.min_m[a] + rng.uniform01() * extent[a];
    } while (T.translation().z() <= 0.0);
    // Uniform rotation: a normalised 4D Gaussian is a uniform unit quaternion.
    Eigen::Quaterniond quat(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    quat.normalize();
    T.linear() = quat.toRotationMatrix();
    const double score = arm_map.manipulability(T);
    JointVector seed(chain.dof());
    for (int i = 0; i < chain.dof(); ++i)
      seed[i] = rng.uniform(chain.joints()[static_cast<std::size_t>(i)].lower,
                            chain.joints()[static_cast<std::size_t>(i)].upper);
    const bool solved = solver.solve(T, seed, rng).ok();
    if (score <= 0.0) {
      ++q.zero;
      q.zero_ik_fail += solved ? 0 : 1;
    } else if (score >= high) {
      ++q.high;
      q.high_ik_ok += solved ? 1 : 0;
    } else {
      ++q.low;
      q.low_ik_ok += solved ? 1 : 0;
    }
  }
  return q;
}

}  // namespace apm::robot
