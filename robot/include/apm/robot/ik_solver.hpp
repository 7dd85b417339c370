#pragma once
// Numerical inverse kinematics for a KinematicChain: Levenberg-Marquardt on the 6D pose error
// with joint limits enforced by projection, and random restarts (seeded) when an attempt stalls.
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "apm/core/random.hpp"
#include "apm/robot/kinematic_chain.hpp"

namespace apm::robot {

struct IkConfig {
  double position_tolerance_m = 1e-3;
  double orientation_tolerance_rad = 1e-2;
  int max_iterations = 40;   // per attempt
  int max_attempts = 30;     // the first starts at the seed, the rest at random in-limit configs
  double initial_damping = 1e-2;  // LM lambda, adapted per step
  // Rotation error is weighted by this length (m per rad) against position error, so a 0.1 rad
  // miss counts like 0.1 * weight metres.
  double orientation_weight_m = 0.3;
  double max_step_rad = 0.8;  // cap on the joint step norm per iteration
  [[nodiscard]] std::string validate() const;
};

enum class IkStatus {
  Success,
  NotConverged,  // no attempt met the tolerances (target likely out of reach)
  InvalidInput,  // wrong seed size, seed outside the limits, bad config
};
const char* toString(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::NotConverged;
  std::string reason;  // empty on success
  JointVector q;       // best configuration found (within limits)
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int attempts = 0;
  int iterations = 0;  // summed over attempts
  [[nodiscard]] bool ok() const { return status == IkStatus::Success; }
};

class IkSolver {
 public:
  explicit IkSolver(const KinematicChain& chain, IkConfig config = {});

  // Solves T_root_tip(q) = T_root_target. Joints whose bit is set in locked_mask keep their seed
  // value (e.g. bit 0 locks the torso of a TIAGo arm chain). The seed must be within limits.
  [[nodiscard]] IkResult solve(const Eigen::Isometry3d& T_root_target, const JointVector& q_seed,
                               core::Rng& rng, std::uint32_t locked_mask = 0) const;

  [[nodiscard]] const IkConfig& config() const { return config_; }

 private:
  const KinematicChain* chain_;
  IkConfig config_;
};

// Position and rotation-vector error (target minus current), both in the root frame.
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& T_current,
                                      const Eigen::Isometry3d& T_target);

}  // namespace apm::robot
