#pragma once
// The TIAGo++ behind core's executability port: a grasp is executable from a base pose if one of
// the arms (best reachability score first, on a tie the one whose wrist target lies nearer its
// shoulder; arms the map rates 0 are skipped) has an IK solution whose arm capsules keep clear of
// the observed world.
//  - IK over torso + arm from a fixed seed (mid torso, the arm's home pose) with restarts drawn
//    from an Rng seeded afresh per call (config.seed), so a check does not depend on what was
//    checked before; if that solution's arm touches the world, the torso is raised to its top
//    (which lifts the elbow clear of the table, as the grasp executor also tries) and the arm
//    solved again with the torso held.
//  - The arm: the same capsules as ArmCollisionChecker (link 1..7 joint origins, then the wrist),
//    of the executor's radius; the gripper is left out (the detector keeps it clear of the TSDF,
//    observed and unobserved; ObservedWorld holds the target's voxels too, which the gripper
//    touches by design). Capsules against the world's voxel spheres exactly (segment-point
//    distance), against its boxes by points along each capsule axis at most half a radius
//    apart (misses only grazes under 3% of the radius deep).
//  - The wrist is rigid with the grasping frame, so it is checked first, before any IK: an arm
//    whose wrist would lie beyond the arm's reach (wristOutOfReach: its IK could only fail) or
//    touch the world is rejected at the cost of one distance or capsule test.
//  - The robot's own body is not checked (the executor's planner does; the observed world is
//    what the reachability map cannot know).
// Eigen only, no FCL: one check costs an IK and a few thousand distance tests (FCL's checker
// probes 300 random configurations for its allowed pairs when built, too slow per grasp).
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "apm/core/grasp_executability.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct TiagoExecutabilityConfig {
  IkConfig ik = [] {
    IkConfig c;
    c.max_attempts = 3;  // the seed, then random restarts: a planning step checks many grasps
    return c;
  }();
  double arm_link_radius_m = 0.035;  // the grasp executor's capsules (GraspExecutionConfig)
  double padding_m = 0.005;
  double wrist_length_m = 0.07;      // last capsule: arm_7 origin this far along its z
  bool retry_top_torso = true;       // second solution with the torso at its top
  std::uint64_t seed = 0x65786563ULL;  // "exec": IK restarts

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
};

// The arm's home (tucked) joints, the same for both arms (their URDF origins mirror).
[[nodiscard]] JointVector tiagoHomeArmJoints();

class TiagoExecutability final : public core::GraspExecutability {
 public:
  // map: orders and filters the arms (null: both arms tried, right first).
  // Throws std::invalid_argument for a null model or a bad config.
  TiagoExecutability(std::shared_ptr<const TiagoModel> model,
                     std::shared_ptr<const ReachabilityMap> map,
                     const TiagoExecutabilityConfig& config = {});

  [[nodiscard]] bool executable(const Eigen::Isometry3d& T_W_G, const core::Pose2& base,
                                const core::ObservedWorld& world) const override;

  // Whether arm `arm` at q = (torso, arm_1..arm_7) from `base` touches `world`.
  [[nodiscard]] bool armTouches(Arm arm, const JointVector& q, const core::Pose2& base,
                                const core::ObservedWorld& world) const;
  // Whether arm `arm`'s wrist capsule touches `world` with its grasping frame at T_W_T.
  [[nodiscard]] bool wristTouches(Arm arm, const Eigen::Isometry3d& T_W_T,
                                  const core::ObservedWorld& world) const;
  // True when arm `arm` has no IK solution (within the IK's tolerances) for its grasping frame at
  // T_B_T (in base_footprint): arm_7's origin, rigid with that frame, would lie beyond the sum of
  // the arm's link lengths from arm_1's origin at any torso height. executable() skips such
  // arms before their IK, which can then only fail.
  [[nodiscard]] bool wristOutOfReach(Arm arm, const Eigen::Isometry3d& T_B_T) const;

 private:
  std::shared_ptr<const TiagoModel> model_;
  std::shared_ptr<const ReachabilityMap> map_;
  TiagoExecutabilityConfig config_;
  // Where arm_7's origin (rigid with the grasping frame) can be: within reach_m of arm_1's
  // origin, which the torso slides from shoulder_lo to shoulder_hi.
  struct WristReach {
    Eigen::Vector3d shoulder_lo = Eigen::Vector3d::Zero(), shoulder_hi = Eigen::Vector3d::Zero();
    double reach_m = std::numeric_limits<double>::infinity();  // infinity: chain not as expected
  };
  [[nodiscard]] static WristReach wristReachOf(const KinematicChain& chain);
  // Distance of arm_7's origin, for the grasping frame at T_B_T, from arm_1's origin's segment;
  // no IK solution within the IK's tolerances exists beyond wristReachLimit.
  [[nodiscard]] double wristDistance(Arm arm, const Eigen::Isometry3d& T_B_T) const;
  [[nodiscard]] double wristReachLimit(Arm arm) const;
  // IK for T_B_T (the torso raised once if the first solution touches), arm clear of world.
  [[nodiscard]] bool armSolves(Arm arm, const Eigen::Isometry3d& T_B_T, const core::Pose2& base,
                               const core::ObservedWorld& world) const;

  std::array<Eigen::Isometry3d, 2> T_T_7_;  // per arm (Arm index): arm_7 link in the grasping frame
  std::array<WristReach, 2> wrist_reach_;   // per arm (Arm index)
};

}  // namespace apm::robot
