#pragma once
// The parallel-jaw gripper in Bullet (private to apm_sim_physics): the palm a kinematic box the
// judge moves, each finger a dynamic box on a prismatic joint (btGeneric6DofSpring2Constraint,
// only y_G free between "touching the other finger" and "fully open") driven by a velocity motor
// whose impulse per step is capped at force * dt, so the squeeze on an object is the force bound.
// Geometry from core::gripperBoxes: fingers along +-y_G, palm behind them along -z_G.
#include <array>

#include "apm/core/gripper_model.hpp"
#include "bullet_world.hpp"

namespace apm::sim::physics {

struct GripperSettings {
  double finger_mass_kg = 0.06;
  double body_friction = 0.0;       // Bullet's per-body coefficient (pairs multiply)
  double collision_margin_m = 0.001;
};

class BulletGripper {
 public:
  // Palm at T_W_G, fingers fully open (max_opening_m), motors off.
  BulletGripper(BulletWorld& world, const Eigen::Isometry3d& T_W_G,
                const core::GripperModel& gripper, const GripperSettings& settings);

  // New palm pose for the next step (Bullet derives the palm's velocity from the change).
  void setPose(const Eigen::Isometry3d& T_W_G);
  // Both fingers close at speed_mps, each pushing with at most force_n.
  void close(double speed_mps, double force_n);

  // Finger centres along y_G of the current pose, -y finger first.
  [[nodiscard]] std::array<double, 2> fingerY_m() const;
  // Gap between the fingers' inner faces.
  [[nodiscard]] double opening_m() const;
  [[nodiscard]] const btRigidBody* finger(int i) const { return fingers_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const btRigidBody* palm() const { return palm_; }

 private:
  Eigen::Isometry3d T_W_G_;
  core::GripperModel gripper_;
  btRigidBody* palm_ = nullptr;
  std::array<btRigidBody*, 2> fingers_{};
  std::array<btGeneric6DofSpring2Constraint*, 2> joints_{};
  Eigen::Isometry3d T_G_palm_ = Eigen::Isometry3d::Identity();
};

}  // namespace apm::sim::physics
