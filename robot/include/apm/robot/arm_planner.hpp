#pragma once
// Arm motion to a grasp: IK for the grasp (torso held at its current height), a pre-grasp
// pre_grasp_offset_m back along the approach (grasp frame -x), RRTConnect (OMPL) in the 7-D arm
// joint space from the current configuration to the pre-grasp within a time budget, random
// shortcutting, then the straight joint-space approach to the grasp. Every state and edge is
// collision checked (ArmCollisionChecker). Failures are statuses with a reason.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/random.hpp"
#include "apm/robot/arm_collision.hpp"
#include "apm/robot/ik_solver.hpp"

namespace apm::robot {

struct ArmPlannerConfig {
  double time_budget_s = 1.0;         // RRTConnect budget
  double pre_grasp_offset_m = 0.05;   // back along the approach axis
  int grasp_ik_candidates = 10;       // IK solutions tried until one is collision free
  double edge_resolution_rad = 0.02;  // max joint step between collision checks on an edge
  int shortcut_attempts = 100;
  IkConfig ik;                        // default 1 mm / 0.01 rad
  [[nodiscard]] std::string validate() const;
};

enum class ArmPlanStatus {
  Success,
  InvalidInput,      // wrong sizes, start outside limits, bad config
  StartInCollision,
  NoIk,              // neither grasp nor pre-grasp has an IK solution (torso fixed)
  GoalInCollision,   // IK solutions exist but all collide
  Timeout,           // RRTConnect found no path within the budget
  ApproachBlocked,   // the pre-grasp -> grasp segment collides
};
const char* toString(ArmPlanStatus status);

struct ArmPlan {
  ArmPlanStatus status = ArmPlanStatus::InvalidInput;
  std::string reason;             // empty on success
  std::vector<JointVector> path;  // 7 arm joints each: start, ..., pre-grasp, grasp
  std::size_t pre_grasp_index = 0;
  double planning_s = 0.0;
  [[nodiscard]] bool ok() const { return status == ArmPlanStatus::Success; }
};

// checker: built for this arm, base pose and torso height, with the scene (target object
// excluded by the caller). q_arm_start: the 7 current arm joints. T_W_G: grasp in world.
ArmPlan planArmToGrasp(const TiagoModel& model, Arm arm, const core::Pose2& base,
                       const ArmCollisionChecker& checker, const JointVector& q_arm_start,
                       const Eigen::Isometry3d& T_W_G, core::Rng& rng,
                       const ArmPlannerConfig& config = {});

// True when the straight joint-space segment a -> b is collision free at `resolution_rad`.
bool segmentFree(const ArmCollisionChecker& checker, const JointVector& a, const JointVector& b,
                 double resolution_rad);

}  // namespace apm::robot
