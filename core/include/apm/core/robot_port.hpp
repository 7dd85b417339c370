#pragma once
// The robot an episode drives, real or simulated: the episode loop (view budget, retries, aborts,
// metrics) is written once against this port; the internal simulator implements it, and so will a
// real TIAGo++ adapter, without the loop changing.
// Calls come from one thread (the episode's); stop() may come from any thread.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "apm/core/grasp.hpp"
#include "apm/core/observation.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

enum class MotionStatus : std::uint8_t {
  Arrived,     // at rest at the commanded base pose, head on the look-at point
  NotArrived,  // stopped short (time, head limits, blocked); the robot is wherever it ended
  Stopped,     // halted by stop()
};
[[nodiscard]] const char* toString(MotionStatus status);

struct MotionReport {
  MotionStatus status = MotionStatus::Arrived;
  double base_distance_m = 0.0;  // xy path length the base travelled
  std::string detail;            // why not arrived
};

// How one grasp attempt ended, as a success criterion sees it.
enum class GraspOutcome : std::uint8_t {
  Success,    // the criterion's success
  Slipped,    // closed on the target but it did not come up with the gripper
  Collided,   // arm or gripper hit the scene on the way
  Missed,     // the fingers closed fully
  NoIk,       // no arm configuration reaches the grasp from the base pose
  NoArmPlan,  // IK exists but no collision-free arm motion within the budget
  Stopped,    // halted by stop() before it ended
};
[[nodiscard]] const char* toString(GraspOutcome outcome);

struct GraspVerdict {
  GraspOutcome outcome = GraspOutcome::NoIk;
  std::string detail;  // arm, base yaw, torso height, what failed
};

// Every attempt is scored by both criteria: `physical` is what the gripper did (planned arm
// motion, clear approach, target carried); `reference` is the authors' (IK without collisions,
// fingers not fully closed after the lift). A robot that cannot tell one reports it as the other.
struct GraspReport {
  GraspVerdict physical;
  GraspVerdict reference;
  double base_distance_m = 0.0;  // moving to the pose the arm is activated from
};

class RobotPort {
 public:
  virtual ~RobotPort() = default;
  // The latest observation: depth image, intrinsics, T_W_C, base pose and its time stamp.
  [[nodiscard]] virtual Observation observe() = 0;
  // Drives the base to base_W with the head on look_at_W, and returns once at rest.
  virtual MotionReport moveBase(const Pose2& base_W, const Eigen::Vector3d& look_at_W) = 0;
  // Places the base at base_W (the pose the policy activates the arm from) and executes the
  // grasp (world frame, VGN convention); returns when the arm is back or the attempt failed.
  virtual GraspReport executeGrasp(const Pose2& base_W, const Grasp& grasp_W) = 0;
  // Halts base, head and arm now; every later command returns Stopped. Thread-safe.
  virtual void stop() = 0;
  [[nodiscard]] virtual bool stopped() const = 0;
};

}  // namespace apm::core
