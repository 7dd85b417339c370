#pragma once
// Collision checking of one TIAGo++ arm (FCL) against the scene and the robot's own body.
//  - arm: a capsule between consecutive joint origins of arm links 1..7 and on to the wrist
//    (radius arm_link_radius_m), plus the gripper's URDF collision boxes;
//  - body: the URDF collision shapes of the torso/base/head links at the current torso height
//    (head at zero) and the base pose;
//  - scene: world-frame boxes and triangle meshes (the sim's ground truth, or TSDF voxels).
// Arm-body pairs that collide in nearly every random configuration (the shoulder against the
// torso it is mounted on) are disabled once at construction, like MoveIt's allowed-collision
// matrix. A checker holds mutable FCL objects: use one per thread.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/random.hpp"
#include "apm/core/triangle_mesh.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

struct CollisionScene {
  std::vector<core::Aabb> boxes_W;              // axis-aligned, world frame
  std::vector<core::TriangleMesh> meshes_W;     // world frame
};

struct ArmCollisionConfig {
  double arm_link_radius_m = 0.055;  // TIAGo arm links are about 0.1 m thick
  double wrist_length_m = 0.07;      // last capsule: arm_7 origin this far along its z
  double padding_m = 0.01;           // added to every arm shape
  // The URDF's gripper boxes (palm hull and the space the open fingers sweep). Off when the
  // gripper is checked separately with its own finger model (the simulator's grasp judge).
  bool include_gripper_shapes = true;
  std::vector<std::string> body_links{"base_link", "torso_fixed_link", "torso_lift_link",
                                      "head_2_link"};
  int allowed_pair_samples = 300;        // random configurations probed for always-colliding pairs
  double always_colliding_fraction = 0.95;
  std::uint64_t seed = 7;                // for those probes
};

class ArmCollisionChecker {
 public:
  // Builds the arm and body shapes; empty error on success.
  struct BuildResult;
  static BuildResult create(std::shared_ptr<const TiagoModel> model, Arm arm,
                            const core::Pose2& base, double torso_m, const CollisionScene& scene,
                            const ArmCollisionConfig& config = {});
  ~ArmCollisionChecker();
  ArmCollisionChecker(ArmCollisionChecker&&) noexcept;
  ArmCollisionChecker& operator=(ArmCollisionChecker&&) noexcept;

  // q_arm: the 7 arm joints (torso fixed at construction). True when any arm shape touches the
  // scene or an enabled body shape.
  [[nodiscard]] bool inCollision(const JointVector& q_arm) const;
  // What collides ("arm segment 3 vs scene box 0"), empty when free.
  [[nodiscard]] std::string describeCollision(const JointVector& q_arm) const;
  [[nodiscard]] int disabledPairCount() const;
  [[nodiscard]] double torso() const;

 private:
  struct Impl;
  explicit ArmCollisionChecker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct ArmCollisionChecker::BuildResult {
  std::unique_ptr<ArmCollisionChecker> checker;  // null on failure
  std::string error;
  [[nodiscard]] bool ok() const { return checker != nullptr; }
};

}  // namespace apm::robot
