#include "apm/core/robot_port.hpp"

namespace apm::core {

const char* toString(MotionStatus status) {
  switch (status) {
    case MotionStatus::Arrived: return "arrived";
    case MotionStatus::NotArrived: return "not_arrived";
    case MotionStatus::Stopped: return "stopped";
  }
  return "unknown";
}

const char* toString(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::Success: return "success";
    case GraspOutcome::Slipped: return "slipped";
    case GraspOutcome::Collided: return "collided";
    case GraspOutcome::Missed: return "missed";
    case GraspOutcome::NoIk: return "no_ik";
    case GraspOutcome::NoArmPlan: return "no_arm_plan";
    case GraspOutcome::Stopped: return "stopped";
  }
  return "unknown";
}

}  // namespace apm::core
