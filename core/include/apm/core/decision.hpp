#pragma once
// What a policy asks the robot to do after one planning step (paper II-A: the first waypoint of
// the chosen path, or the grasp once the base has reached the path's goal).
#include <cstdint>

#include <Eigen/Core>

#include "apm/core/grasp.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

enum class DecisionKind : std::uint8_t {
  Move,   // drive the base to next_base_W, point the head at look_at_W, take the next image
  Grasp,  // execute `grasp` from next_base_W
  Abort,  // give up; abort_reason says why
};
[[nodiscard]] const char* toString(DecisionKind kind);

enum class AbortReason : std::uint8_t {
  None,
  ViewBudget,   // the view budget ran out without an executable grasp
  NoPath,       // no candidate goal could be reached
  NoGraspInReach,     // Naive: within its grasp radius of the target and no grasp to execute
  LowInformationGain, // Breyer et al.: the best view's IG fell below the policy's minimum
};
[[nodiscard]] const char* toString(AbortReason reason);

struct Decision {
  DecisionKind kind = DecisionKind::Abort;
  AbortReason abort_reason = AbortReason::None;
  // Move: at most max_step_m toward the chosen path's waypoint ~5 cells ahead, facing the target.
  // Grasp: where the arm is activated (current position, the base yaw that reaches best).
  Pose2 next_base_W;
  Eigen::Vector3d look_at_W = Eigen::Vector3d::Zero();  // the rough target's centre
  Grasp grasp;           // Grasp only
  int grasp_index = -1;  // into StepSnapshot::grasps; -1 unless Grasp
};

[[nodiscard]] inline Decision abortDecision(AbortReason reason, const Pose2& base_W,
                                            const Eigen::Vector3d& look_at_W) {
  Decision d;
  d.kind = DecisionKind::Abort;
  d.abort_reason = reason;
  d.next_base_W = base_W;
  d.look_at_W = look_at_W;
  return d;
}

}  // namespace apm::core
