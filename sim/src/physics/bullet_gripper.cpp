#include "bullet_gripper.hpp"

#include "object_shape.hpp"

namespace apm::sim::physics {
namespace {
constexpr int kClosingAxis = 1;  // linear y of the joint frame (= y_G)
}  // namespace

BulletGripper::BulletGripper(BulletWorld& world, const Eigen::Isometry3d& T_W_G,
                             const core::GripperModel& gripper, const GripperSettings& settings)
    : T_W_G_(T_W_G), gripper_(gripper) {
  // The boxes of the open gripper at the identity pose give each body's frame in G.
  const auto boxes = core::gripperBoxes(Eigen::Isometry3d::Identity(), gripper);
  T_G_palm_ = boxes[2].T_W_B;

  BodySpec palm;
  palm.shape = makeBox(world, boxes[2].half_extents_m, settings.collision_margin_m);
  palm.T_W_body = toBt(T_W_G * T_G_palm_);
  palm.friction = settings.body_friction;
  palm.group = kGroupPalm;
  palm.kinematic = true;
  palm.name = "palm";
  palm_ = world.addBody(palm);

  const double half_t = 0.5 * gripper.finger_thickness_m;
  const double open_y = 0.5 * gripper.max_opening_m + half_t;
  for (std::size_t i = 0; i < 2; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;
    const Eigen::Isometry3d T_G_finger = boxes[i].T_W_B;
    BodySpec spec;
    auto* shape = makeBox(world, boxes[i].half_extents_m, settings.collision_margin_m);
    spec.shape = shape;
    spec.mass_kg = settings.finger_mass_kg;
    shape->calculateLocalInertia(spec.mass_kg, spec.inertia);
    spec.T_W_body = toBt(T_W_G * T_G_finger);
    spec.friction = settings.body_friction;
    spec.group = kGroupFinger;
    spec.name = i == 0 ? "finger -y" : "finger +y";
    fingers_[i] = world.addBody(spec);

    // Joint frames with G's axes: in the palm at G's origin, in the finger on its centre line at
    // G's z = 0, so the joint's linear y is the finger centre's y_G.
    const btTransform frame_palm = toBt(T_G_palm_.inverse());
    btTransform frame_finger = btTransform::getIdentity();
    frame_finger.setOrigin(btVector3(0, 0, -T_G_finger.translation().z()));
    auto joint = std::make_unique<btGeneric6DofSpring2Constraint>(*palm_, *fingers_[i], frame_palm,
                                                                  frame_finger);
    // From touching the other finger (inner face at the centre) to fully open.
    const double lo = side < 0 ? -open_y : half_t;
    const double hi = side < 0 ? -half_t : open_y;
    joint->setLinearLowerLimit(btVector3(0, lo, 0));
    joint->setLinearUpperLimit(btVector3(0, hi, 0));
    joint->setAngularLowerLimit(btVector3(0, 0, 0));
    joint->setAngularUpperLimit(btVector3(0, 0, 0));
    // Stiff locked axes: the gripper is rigid; Bullet's default ERP 0.2 lets a loaded finger sag.
    for (int axis = 0; axis < 6; ++axis) joint->setParam(BT_CONSTRAINT_STOP_ERP, 0.8, axis);
    joints_[i] = joint.get();
    world.addConstraint(std::move(joint), true);
  }
}

void BulletGripper::setPose(const Eigen::Isometry3d& T_W_G) {
  T_W_G_ = T_W_G;
  palm_->setWorldTransform(toBt(T_W_G * T_G_palm_));
}

void BulletGripper::close(double speed_mps, double force_n) {
  for (std::size_t i = 0; i < 2; ++i) {
    const double inward = i == 0 ? 1.0 : -1.0;  // d(y)/dt: the -y finger moves to +y and back
    joints_[i]->enableMotor(kClosingAxis, true);
    // Spring2's linear motor drives v_A - v_B along the axis, i.e. the joint position (B's frame
    // relative to A's) moves at minus the target velocity.
    joints_[i]->setTargetVelocity(kClosingAxis, -inward * speed_mps);
    // Spring2 caps the motor row's impulse per step at max_force / fps = force * dt: a real
    // force bound (checked: a blocked finger presses with exactly force_n).
    joints_[i]->setMaxMotorForce(kClosingAxis, force_n);
  }
}

std::array<double, 2> BulletGripper::fingerY_m() const {
  const Eigen::Vector3d y = T_W_G_.linear().col(1);
  std::array<double, 2> out{};
  for (std::size_t i = 0; i < 2; ++i)
    out[i] = y.dot(toEigen(fingers_[i]->getWorldTransform().getOrigin()) - T_W_G_.translation());
  return out;
}

double BulletGripper::opening_m() const {
  const auto y = fingerY_m();
  return y[1] - y[0] - gripper_.finger_thickness_m;
}

}  // namespace apm::sim::physics
