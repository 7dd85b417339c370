#pragma once
// A Scene as Bullet bodies (private to apm_sim_physics): the floor plane, the table's five boxes
// and the floor obstacles static, every object dynamic with its model's mass and primitive shape.
#include <string>
#include <vector>

#include "apm/sim/scene.hpp"
#include "bullet_world.hpp"
#include "object_shape.hpp"

namespace apm::sim::physics {

struct SceneBodies {
  std::vector<btRigidBody*> objects;          // scene.objects order
  std::vector<Eigen::Isometry3d> T_C_O;       // object frame in each body's centre-of-mass frame
};

// body_friction: Bullet's per-body coefficient (pairs multiply).
SceneBodies addScene(BulletWorld& world, const Scene& scene, const ObjectCatalog& catalog,
                     const ShapeSettings& shapes, double body_friction);

// "object 2 (025_mug)", and "table top" / "table leg 3" for Table::boxes() indices: the names the
// approach check and the contact reports share.
std::string objectName(const Scene& scene, std::size_t i);
std::string tableBoxName(std::size_t i);

}  // namespace apm::sim::physics
