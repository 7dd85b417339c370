#pragma once
// One episode over the robot port, written once for the simulator and a real robot: each planning
// step takes the latest observation, lets the policy decide, and executes the decision (a move, a
// grasp, or the end). As the reference, a failed grasp makes the policy forget the target and the
// base back off, and the episode goes on within its view budget; an IK failure simply goes on.
// Step it one planning step at a time, or run it to the end; stop() from any thread halts the
// robot and ends the episode at the next check.
#include <atomic>
#include <optional>

#include <Eigen/Core>

#include "apm/core/aabb.hpp"
#include "apm/core/policy.hpp"
#include "apm/core/robot_port.hpp"
#include "apm/core/step_snapshot.hpp"
#include "apm/experiments/episode_result.hpp"

namespace apm::experiments {

struct EpisodeLoopConfig {
  int max_views = 30;       // the reference's episode budget
  double back_off_m = 0.5;  // after a failed grasp the base backs off this far (reference)
  SuccessCriterion criterion = SuccessCriterion::Reference;  // decides success and retries
};

// The reference after a failed grasp: the base moves back_off_m straight away from the target.
[[nodiscard]] core::Pose2 backedOff(const core::Pose2& base_W, const Eigen::Vector3d& target_W,
                                    double back_off_m);

[[nodiscard]] EpisodeOutcome episodeOutcomeOf(core::GraspOutcome outcome);

class EpisodeLoop {
 public:
  // The robot and the policy must outlive the loop. target_W: the rough target's centre, what the
  // base backs off from.
  EpisodeLoop(core::RobotPort& robot, core::Policy& policy, const Eigen::Vector3d& target_W,
              EpisodeLoopConfig config);

  // One planning step: observe, decide, execute. Returns false (and does nothing) once the
  // episode has ended. `snapshot` (optional) receives what the step saw and decided.
  bool step(core::StepSnapshot* snapshot = nullptr);
  // Steps until the episode ends.
  void runToEnd();
  // Thread-safe: halts the robot; the episode ends (stopped) before its next command.
  void stop();

  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] bool stoppedByUser() const { return stop_requested_.load(); }
  // The episode so far: outcome and detail are final once finished(); spec, config and wall
  // time are the caller's.
  [[nodiscard]] const EpisodeResult& result() const { return result_; }
  // The last step's decision; nullopt before the first step.
  [[nodiscard]] const std::optional<core::Decision>& lastDecision() const { return last_decision_; }

 private:
  void executeGrasp(int step, const core::Decision& decision);
  void endIfStopped();
  void finish(const std::string& end_reason);

  core::RobotPort* robot_;
  core::Policy* policy_;
  Eigen::Vector3d target_W_;
  EpisodeLoopConfig config_;
  EpisodeResult result_;
  std::optional<core::Decision> last_decision_;
  std::optional<EpisodeOutcome> last_failure_;  // the deciding criterion's, of executed attempts
  std::string last_failure_detail_;
  double plan_ms_sum_ = 0.0;
  bool finished_ = false;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace apm::experiments
