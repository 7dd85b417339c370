#pragma once
// Bullet collision shape and mass properties of an ObjectModel (private to apm_sim_physics).
#include "apm/sim/object_model.hpp"
#include "bullet_world.hpp"

namespace apm::sim::physics {

struct ShapeSettings {
  double collision_margin_m = 0.001;  // convex margin; boxes/cylinders keep their outer size
  int tube_wall_segments = 24;        // boxes around a tube's ring
};

struct ObjectShape {
  btCompoundShape* shape = nullptr;  // children in the centre-of-mass frame C; owned by the world
  Eigen::Isometry3d T_O_C = Eigen::Isometry3d::Identity();  // principal frame in the object frame
  btVector3 inertia{0, 0, 0};        // principal moments at the model's mass
};

// One compound per model: Box -> btBoxShape, Sphere -> btSphereShape, Cylinder ->
// btCylinderShapeZ, Capsule -> btCapsuleShapeZ, Tube -> a ring of boxes (outer faces tangent to
// the outer radius) plus a bottom disc, Mesh -> btConvexHullShape of its vertices. The mass is
// spread by volume (uniform density); btCompoundShape::calculatePrincipalAxisTransform then gives
// the centre of mass and the principal inertia, and the children are moved into that frame.
ObjectShape buildObjectShape(BulletWorld& world, const ObjectModel& model,
                             const ShapeSettings& settings);

// A box shape with the margin kept inside its outer size (and below a tenth of its thinnest half
// extent, as Bullet's own safe margin).
btBoxShape* makeBox(BulletWorld& world, const Eigen::Vector3d& half_extents_m, double margin_m);

}  // namespace apm::sim::physics
