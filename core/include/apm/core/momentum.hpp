#pragma once
// Momentum against oscillation (paper II-E, reference actpermoma.py): the robot keeps turning
// around the target in the direction it chose last step unless a candidate turning the other way
// has a utility higher by more than the momentum (reference: 800 in grasp mode, 400 exploring).
// A candidate's turning direction is the sign of the azimuth change (around the target, from the
// robot's azimuth) of its path's middle point, as the reference's paths_go_left.
// Deadlock guard: if the best candidate is the one chosen last step and the robot made no progress
// since (azimuth change < deadlock_azimuth_rad, reference 0.0175 rad, and, unless
// deadlock_min_progress_m is 0, its distance to that goal shrank by less than that), the candidate
// is dropped and the best of the others is taken (reference: plain argmax, no momentum).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apm::core {

struct MomentumConfig {
  double grasp_mode_momentum = 800.0;  // paper's best setting
  double explore_momentum = 400.0;     // reference: 800 * gain weight 0.5
  double deadlock_azimuth_rad = 0.0175;
  // Radial progress also counts (a goal straight ahead keeps its azimuth while the robot drives
  // to it; the reference's azimuth-only guard would drop it every other step). 0 = reference.
  double deadlock_min_progress_m = 0.02;

  [[nodiscard]] std::string validate() const;
  bool operator==(const MomentumConfig&) const = default;
};

struct MomentumCandidate {
  int id = 0;                   // stable across steps (the goal index)
  double utility = 0.0;         // eq. (1)
  int direction = 0;            // +1 counter-clockwise, -1 clockwise
  double goal_distance_m = 0.0; // robot to the candidate's goal (deadlock progress)
};

// +1 if the path's middle point lies counter-clockwise of the robot around the target, else -1
// (the reference counts "no change" as its "left", i.e. clockwise here).
[[nodiscard]] int turnDirection(std::span<const Eigen::Vector2d> path_W,
                                const Eigen::Vector2d& robot_W, const Eigen::Vector2d& target_W);
// Azimuth of p around the target, in (-pi, pi].
[[nodiscard]] double azimuthAround(const Eigen::Vector2d& p_W, const Eigen::Vector2d& target_W);

class MomentumSelector {
 public:
  using Config = MomentumConfig;
  explicit MomentumSelector(const Config& config = Config{});

  // Index into candidates of the choice (-1 for none); remembers it for the next step.
  // robot_azimuth_rad: the robot's azimuth around the target now.
  int select(std::span<const MomentumCandidate> candidates, double momentum,
             double robot_azimuth_rad);
  void reset();

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] std::optional<int> lastDirection() const { return last_direction_; }
  [[nodiscard]] bool lastWasDeadlock() const { return last_deadlock_; }

 private:
  Config config_;
  std::optional<int> last_direction_;
  std::optional<int> last_id_;
  double last_azimuth_rad_ = 0.0;
  double last_goal_distance_m_ = 0.0;
  bool last_deadlock_ = false;
};

}  // namespace apm::core
