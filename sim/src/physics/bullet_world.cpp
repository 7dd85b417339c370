#include "bullet_world.hpp"

#include <stdexcept>

namespace apm::sim::physics {

int collisionMask(CollisionGroup group) {
  switch (group) {
    case kGroupStatic: return kGroupObject | kGroupFinger;
    case kGroupObject: return kGroupStatic | kGroupObject | kGroupPalm | kGroupFinger;
    case kGroupPalm: return kGroupObject;
    case kGroupFinger: return kGroupStatic | kGroupObject;
  }
  return 0;
}

btTransform toBt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                          R(2, 2));
  return btTransform(basis, toBt(Eigen::Vector3d(T.translation())));
}

Eigen::Isometry3d toEigen(const btTransform& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = b[r][c];
  out.translation() = toEigen(T.getOrigin());
  return out;
}

BulletWorld::BulletWorld(double gravity_mps2, int solver_iterations)
    : collision_config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(collision_config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      world_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), collision_config_.get())) {
  world_->setGravity(btVector3(0, 0, -gravity_mps2));
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = solver_iterations;
  // Friction along two tangent directions per contact point. Bullet's default is one (along the
  // sliding velocity, or an arbitrary tangent at rest), which leaves a held object free to creep
  // along the other tangent.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  // PyBullet's: stop iterating once the impulses have converged.
  info.m_leastSquaresResidualThreshold = 1e-7;
}

BulletWorld::~BulletWorld() {
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it)
    world_->removeConstraint(it->get());
  for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) world_->removeRigidBody(it->get());
}

btRigidBody* BulletWorld::addBody(const BodySpec& spec) {
  if (spec.shape == nullptr) throw std::logic_error("BulletWorld::addBody: no shape");
  btRigidBody::btRigidBodyConstructionInfo info(spec.mass_kg, nullptr, spec.shape, spec.inertia);
  info.m_startWorldTransform = spec.T_W_body;
  info.m_friction = spec.friction;
  info.m_restitution = 0.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  auto body = std::make_unique<btRigidBody>(info);
  if (spec.kinematic) {
    // A zero-mass body is flagged static; a static body is put to sleep and never gets its
    // velocity from the poses we set, so swap the flag.
    body->setCollisionFlags((body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                            btCollisionObject::CF_KINEMATIC_OBJECT);
  }
  // Friction anchors: a sticking contact keeps its points and its friction rows also correct
  // tangential drift, instead of re-creating points every step; without them a held box wobbles
  // by a degree or two in the fingers.
  body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  body->setUserIndex(static_cast<int>(names_.size()));
  names_.push_back(spec.name);
  btRigidBody* raw = body.get();
  world_->addRigidBody(raw, spec.group, collisionMask(spec.group));
  // No sleeping: a body put to sleep mid-grasp would stop reacting, and the short runs gain
  // nothing from it. (After adding: addRigidBody sets its own activation state.)
  if (!raw->isStaticObject()) raw->setActivationState(DISABLE_DEACTIVATION);
  bodies_.push_back(std::move(body));
  return raw;
}

void BulletWorld::addConstraint(std::unique_ptr<btTypedConstraint> constraint,
                                bool disable_collisions) {
  world_->addConstraint(constraint.get(), disable_collisions);
  constraints_.push_back(std::move(constraint));
}

void BulletWorld::step(double dt_s) {
  world_->stepSimulation(dt_s, 0);
  ++steps_;
}

const std::string& BulletWorld::nameOf(const btCollisionObject* body) const {
  static const std::string unknown = "?";
  const int i = body ? body->getUserIndex() : -1;
  if (i < 0 || static_cast<std::size_t>(i) >= names_.size()) return unknown;
  return names_[static_cast<std::size_t>(i)];
}

std::vector<const btCollisionObject*> BulletWorld::contactsOf(const btCollisionObject* body,
                                                               double tolerance_m) const {
  std::vector<const btCollisionObject*> out;
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    if (a != body && b != body) continue;
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts(); ++c)
      if (manifold->getContactPoint(c).getDistance() <= tolerance_m) touching = true;
    const btCollisionObject* other = (a == body) ? b : a;
    bool seen = false;
    for (const auto* o : out) seen = seen || o == other;
    if (touching && !seen) out.push_back(other);
  }
  return out;
}

}  // namespace apm::sim::physics
