#pragma once
// Tessellated primitive shapes, centred at the origin of their own frame.
// Used to render scenes (OSMesa) and, for non-convex shapes, as FCL meshes.
#include "apm/core/triangle_mesh.hpp"

namespace apm::sim {

// Box with the given full extents along x, y, z.
core::TriangleMesh makeBoxMesh(const Eigen::Vector3d& size_m);
// UV sphere; `segments` around the equator (rings = segments / 2).
core::TriangleMesh makeSphereMesh(double radius_m, int segments = 48);
// Closed cylinder along z, height centred on the origin.
core::TriangleMesh makeCylinderMesh(double radius_m, double height_m, int segments = 48);
// Capsule along z: a cylinder of length length_m (between sphere centres) with hemispherical caps.
core::TriangleMesh makeCapsuleMesh(double radius_m, double length_m, int segments = 32);
// Hollow cylinder (a mug's wall) along z, with a closed bottom of thickness bottom_m at z = -h/2.
core::TriangleMesh makeTubeMesh(double outer_radius_m, double inner_radius_m, double height_m,
                                double bottom_m, int segments = 48);
// Square plane in z = 0, normal +z, side length side_m (a floor).
core::TriangleMesh makePlaneMesh(double side_m);

}  // namespace apm::sim
