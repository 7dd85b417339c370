#pragma once
// One Bullet dynamics world and everything in it, owned together (private to apm_sim_physics).
// Bullet leaves ownership of shapes, bodies and constraints to the caller; this class keeps them
// and tears them down in the order Bullet needs (constraints, then bodies, then the world).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

namespace apm::sim::physics {

// Collision filter groups: the palm touches objects only (a kinematic body gets no response from
// static ones anyway), fingers touch objects and static geometry but not each other or the palm.
enum CollisionGroup : int {
  kGroupStatic = 1 << 0,
  kGroupObject = 1 << 1,
  kGroupPalm = 1 << 2,
  kGroupFinger = 1 << 3,
};
int collisionMask(CollisionGroup group);

inline btVector3 toBt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform toBt(const Eigen::Isometry3d& T);
Eigen::Isometry3d toEigen(const btTransform& T);

struct BodySpec {
  btCollisionShape* shape = nullptr;  // owned by the world (from own())
  double mass_kg = 0.0;               // 0: static or kinematic
  btVector3 inertia{0, 0, 0};         // principal moments in the body frame
  btTransform T_W_body = btTransform::getIdentity();
  double friction = 0.0;              // Bullet's per-body coefficient
  CollisionGroup group = kGroupStatic;
  bool kinematic = false;
  std::string name;                   // for contact reports ("table top", "object 1 (061_foam_brick)")
};

class BulletWorld {
 public:
  // Gravity along -z; solver_iterations of the sequential-impulse solver.
  BulletWorld(double gravity_mps2, int solver_iterations);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  template <class Shape>
  Shape* own(std::unique_ptr<Shape> shape) {
    Shape* raw = shape.get();
    shapes_.push_back(std::move(shape));
    return raw;
  }
  btRigidBody* addBody(const BodySpec& spec);
  // The world keeps the constraint; disable_collisions between its two bodies.
  void addConstraint(std::unique_ptr<btTypedConstraint> constraint, bool disable_collisions);

  // Exactly one fixed step of dt (Bullet's variable-step mode with one substep, so no time
  // accumulator decides how many steps run).
  void step(double dt_s);
  [[nodiscard]] int steps() const { return steps_; }

  // Name given in BodySpec ("?" for an unknown object).
  [[nodiscard]] const std::string& nameOf(const btCollisionObject* body) const;
  // Bodies in contact with `body` (a contact point closer than tolerance_m), each once, in the
  // order Bullet keeps its manifolds (deterministic).
  [[nodiscard]] std::vector<const btCollisionObject*> contactsOf(const btCollisionObject* body,
                                                                  double tolerance_m) const;

  btDiscreteDynamicsWorld& world() { return *world_; }

 private:
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  std::vector<std::string> names_;  // by body user index
  int steps_ = 0;
};

}  // namespace apm::sim::physics
