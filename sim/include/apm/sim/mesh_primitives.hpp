#pragma once
// Tessellated primitive shapes, centred at the origin of their own frame.
// Used to render scenes (OSMesa) and, for non-convex shapes, as FCL meshes.
// All solids are closed (every edge shared by exactly two triangles, shared vertex indices),
// wound counter-clockwise seen from outside, and have their vertices exactly on the nominal
// surface (curved shapes are inscribed polyhedra). Round shapes start their rings at +x.
// Non-positive or non-finite sizes, or too few segments, throw std::invalid_argument.
#include "apm/core/triangle_mesh.hpp"

namespace apm::sim {

// Box with the given full extents along x, y, z.
core::TriangleMesh makeBoxMesh(const Eigen::Vector3d& size_m);
// UV sphere; `segments` (>= 4) around the equator, rings = segments / 2, one vertex per pole.
core::TriangleMesh makeSphereMesh(double radius_m, int segments = 48);
// Closed cylinder along z, height centred on the origin; segments >= 3.
core::TriangleMesh makeCylinderMesh(double radius_m, double height_m, int segments = 48);
// Capsule along z: a cylinder of length length_m >= 0 (between sphere centres) with hemispherical
// caps of max(1, segments / 4) latitude steps each; segments >= 4.
core::TriangleMesh makeCapsuleMesh(double radius_m, double length_m, int segments = 32);
// Hollow cylinder (a mug's wall) along z, with a closed bottom of thickness bottom_m at z = -h/2.
// Requires 0 < inner < outer and 0 < bottom_m < height_m; the inner floor faces +z.
core::TriangleMesh makeTubeMesh(double outer_radius_m, double inner_radius_m, double height_m,
                                double bottom_m, int segments = 48);
// Square plane in z = 0, normal +z, side length side_m (a floor): two triangles, an open sheet
// (the one primitive that is not closed).
core::TriangleMesh makePlaneMesh(double side_m);

}  // namespace apm::sim
