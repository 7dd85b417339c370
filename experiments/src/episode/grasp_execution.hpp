#pragma once
// Executes a policy's Grasp in the simulator and scores it by both success criteria.
// (arm, base yaw) candidates (the base turns in place, as the reference solves IK over arm and base
// yaw) come either ordered by the reachability map (ActPerMoMa's machinery) or as the authors'
// baselines take them (left arm, the base's own yaw first, no map). Then:
//  - physical (ours): IK with the torso free to find the torso height (then the highest torso),
//    OMPL + FCL arm motion from the home configuration to the pre-grasp (5 cm back) and on to the
//    grasp against the simulator's true geometry (the target excluded: the gripper closes on it),
//    then the Bullet judge (gripper sweep along the approach, closing, 5 cm lift, target carried);
//  - reference (the authors'): IK at the reference torso height without any collision check, the
//    arm teleported there, fingers closed, 5 cm lift, success if the fingers did not close fully.
// Both read one Bullet simulation of the grasp (the gripper is placed at the grasp pose either way).
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "apm/core/grasp.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/random.hpp"
#include "apm/core/robot_port.hpp"
#include "apm/robot/arm_collision.hpp"
#include "apm/robot/arm_planner.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/sim/grasp_judge.hpp"
#include "apm/sim/scene.hpp"

namespace apm::experiments {

// Which (arm, base yaw) pairs an attempt tries, in order.
enum class ArmCandidates : std::uint8_t {
  // Both arms x base_yaw_count yaws, best reachability first; none the map rates unreachable
  // (a grasp it rates unreachable from every yaw is tried as LeftArmOwnYawFirst: the IK decides).
  RankedByReachability,
  // The authors' baselines: the left arm alone at every one of the base_yaw_count yaws, the base's
  // own first (offsets 0, +d, -d, +2d, ... with d = 2 pi / base_yaw_count: their IK over base yaw
  // and arm restarts from random yaws), the reachability map not consulted.
  LeftArmOwnYawFirst,
  // The left arm at the base's own yaw and the yaws nearest it, max_candidates in all, no map.
  LeftArmNearOwnYaw,
};
// "ranked_by_reachability", "left_arm_own_yaw_first", "left_arm_near_own_yaw".
[[nodiscard]] const char* toString(ArmCandidates candidates);
// Throws std::invalid_argument naming the string if unknown.
[[nodiscard]] ArmCandidates armCandidatesFromString(const std::string& name);

struct GraspExecutionConfig {
  ArmCandidates arm_candidates = ArmCandidates::RankedByReachability;
  robot::ArmPlannerConfig arm_planner;  // RRTConnect budget, pre-grasp offset 0.05 m, IK
  robot::IkConfig torso_ik;             // IK over torso + arm, to choose the torso height
  // The robot model's default capsules (0.055 m + 0.01 m padding) are sized for free-space
  // planning; a side grasp of an 8 cm tall object puts the wrist 4 cm above the table, and the
  // TIAGo forearm and wrist (the segments that come near it) are about 7 cm thick.
  robot::ArmCollisionConfig arm_collision = [] {
    robot::ArmCollisionConfig c;
    c.arm_link_radius_m = 0.035;
    c.padding_m = 0.005;
    // The gripper is the judge's: it sweeps the finger model the detector planned the grasp
    // with along the approach against the same ground truth (the URDF's finger-space box would
    // collide with whatever the fingers close around).
    c.include_gripper_shapes = false;
    return c;
  }();
  sim::GraspJudgeConfig judge;
  core::GripperModel gripper;
  int base_yaw_count = 16;  // the base may turn in place to this many yaws (22.5 deg apart)
  int max_candidates = 6;   // (arm, yaw) pairs tried, best reachability first
  // The reference criterion's IK: torso fixed at 0.15 m, 15 trials, 1 cm tolerance (pinocchio in
  // the authors' task); no collision model.
  double reference_torso_m = 0.15;
  robot::IkConfig reference_ik = [] {
    robot::IkConfig c;
    c.position_tolerance_m = 0.01;
    c.max_attempts = 15;
    return c;
  }();
  [[nodiscard]] std::string validate() const;
};

// The arm's home (tucked) joints, the same values for both arms (their URDF origins mirror).
[[nodiscard]] robot::JointVector homeArmJoints();

// base: where the base stands when the arm is activated; grasp: VGN-convention grasp in world.
// Each verdict's detail names the arm, base yaw and torso height.
[[nodiscard]] core::GraspReport executeGrasp(const std::shared_ptr<const robot::TiagoModel>& model,
                                             const robot::ReachabilityMap* reachability,
                                             const sim::Scene& scene, const core::Pose2& base,
                                             const core::Grasp& grasp, core::Rng& rng,
                                             const GraspExecutionConfig& config);

}  // namespace apm::experiments
