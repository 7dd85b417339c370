#pragma once
// Geometry on world-frame triangle meshes for the scene preview: bounds, a box's mesh, vertex
// clustering down to a triangle budget, the convex hull of points in the xy plane and the nearest
// hit of a ray among several meshes. Plain functions of their inputs, safe from any thread.
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "apm/core/aabb.hpp"
#include "apm/core/triangle_mesh.hpp"
#include "apm/sim/scene.hpp"

namespace apm::app {

// The tightest box around the vertices; an empty mesh gives min = +inf, max = -inf.
[[nodiscard]] core::Aabb meshBounds(const core::TriangleMesh& mesh);

// The box's closed mesh in the world frame (its T_W_B applied).
[[nodiscard]] core::TriangleMesh worldBoxMesh(const sim::OrientedBox& box);

// Vertex clustering: vertices in one grid cell merge into their mean; triangles that collapse
// or repeat (in any vertex order) are dropped. The cell starts at 1/256 of the bounds' diagonal
// and grows by 1.25 until at most max_triangles remain. A mesh already within the budget comes
// back unchanged. max_triangles 0 gives no triangles.
[[nodiscard]] core::TriangleMesh clusteredMesh(const core::TriangleMesh& mesh, std::size_t max_triangles);

// Andrew's monotone chain: the convex hull counter-clockwise, starting at the point of least x
// (then least y), without repeated or collinear points. Fewer than three distinct points, or all
// on a line, give the distinct extreme points (at most two).
[[nodiscard]] std::vector<Eigen::Vector2d> convexHullXy(std::vector<Eigen::Vector2d> points);
// The hull of the vertices' xy: the mesh's footprint on the floor.
[[nodiscard]] std::vector<Eigen::Vector2d> footprintXy(const core::TriangleMesh& mesh);

// A mesh with its bounds, which a ray must meet before its triangles are tried.
struct BoundedMesh {
  core::TriangleMesh mesh_W;
  core::Aabb bounds_W;
};
[[nodiscard]] BoundedMesh bounded(core::TriangleMesh mesh_W);

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // along the direction: point o + t d
  int mesh = -1;  // into the meshes; -1: nothing hit
};

// The nearest hit of the ray o + t d (t > 0) on any triangle (two-sided) of any mesh. On equal t
// the earlier mesh wins. d need not be unit length.
[[nodiscard]] RayHit nearestRayHit(const std::vector<BoundedMesh>& meshes, const Eigen::Vector3d& o,
                                   const Eigen::Vector3d& d);

}  // namespace apm::app
