#pragma once
// The TIAGo++ as the project uses it: a URDF (robot/data/tiago_dual.urdf by default) and the
// kinematic chains read from it, all rooted at base_footprint (floor level, x forward, z up).
//  - head chain: torso_lift_joint, head_1_joint (pan), head_2_joint (tilt) -> head camera optical
//    frame (z forward, x right, y down; see apm/core/camera.hpp);
//  - arm chains: torso_lift_joint, arm_<side>_1..7_joint -> gripper_<side>_grasping_frame
//    (x = approach, y = closing direction).
// The base pose (SE(2)) comes on top: T_W_B = Pose2::toIsometry().
#include <array>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "apm/core/pose2.hpp"
#include "apm/robot/kinematic_chain.hpp"
#include "apm/robot/urdf.hpp"

namespace apm::robot {

enum class Arm { Left = 0, Right = 1 };
inline constexpr std::array<Arm, 2> kArms = {Arm::Left, Arm::Right};
const char* armName(Arm arm);  // "left" / "right"

// Frame and joint names; defaults are the PAL names.
struct TiagoModelConfig {
  std::string urdf_path;  // empty: the URDF shipped in robot/data
  std::string base_link = "base_footprint";
  std::string camera_frame = "xtion_rgb_optical_frame";
  std::string grasp_frame_left = "gripper_left_grasping_frame";
  std::string grasp_frame_right = "gripper_right_grasping_frame";
};

// Index layout of the chains (fixed by the URDF, checked on load).
inline constexpr int kHeadDof = 3;  // torso, pan, tilt
inline constexpr int kArmDof = 8;   // torso, arm 1..7

class TiagoModel {
 public:
  struct LoadResult;
  static LoadResult load(const TiagoModelConfig& config = {});
  // Path of the URDF shipped with the project.
  static std::string defaultUrdfPath();

  [[nodiscard]] const UrdfModel& urdf() const { return urdf_; }
  [[nodiscard]] const KinematicChain& headChain() const { return head_; }
  [[nodiscard]] const KinematicChain& armChain(Arm arm) const {
    return arm == Arm::Left ? arm_left_ : arm_right_;
  }

  // Camera optical frame in base_footprint / world.
  [[nodiscard]] Eigen::Isometry3d T_B_C(double torso_m, double pan_rad, double tilt_rad) const;
  [[nodiscard]] Eigen::Isometry3d T_W_C(const core::Pose2& base, double torso_m, double pan_rad,
                                        double tilt_rad) const;
  // Grasping frame; q = (torso, arm_1..arm_7).
  [[nodiscard]] Eigen::Isometry3d T_B_G(Arm arm, const JointVector& q) const;
  [[nodiscard]] Eigen::Isometry3d T_W_G(const core::Pose2& base, Arm arm,
                                        const JointVector& q) const;

  // Torso limits (shared by all chains).
  [[nodiscard]] double torsoLower() const { return head_.joints()[0].lower; }
  [[nodiscard]] double torsoUpper() const { return head_.joints()[0].upper; }

 private:
  UrdfModel urdf_;
  KinematicChain head_;
  KinematicChain arm_left_;
  KinematicChain arm_right_;
};

struct TiagoModel::LoadResult {
  std::shared_ptr<const TiagoModel> model;  // null on failure
  std::string error;
  [[nodiscard]] bool ok() const { return model != nullptr; }
};

}  // namespace apm::robot
