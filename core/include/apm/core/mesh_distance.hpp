#pragma once
// Exact distance from points to a triangle mesh, restricted to a region of interest: triangles
// are binned into a uniform grid so a query only visits the cells near it. Used to score
// reconstructions against ground truth (tests, demo summary), not in the planning loop.
#include <vector>

#include <Eigen/Core>

#include "apm/core/aabb.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::core {

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class MeshDistance {
 public:
  // Keeps the triangles that touch region_W grown by max_distance_m; queries farther than
  // max_distance_m from every triangle return max_distance_m.
  MeshDistance(const TriangleMesh& mesh_W, const Aabb& region_W, double max_distance_m,
               double cell_m = 0.01);

  [[nodiscard]] double distance(const Eigen::Vector3d& p_W) const;
  [[nodiscard]] std::size_t triangleCount() const { return tris_.size(); }

 private:
  struct Tri {
    Eigen::Vector3d a, b, c;
  };
  [[nodiscard]] Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const;
  [[nodiscard]] bool inGrid(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  [[nodiscard]] std::size_t cellIndex(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.x()) * static_cast<std::size_t>(dims_.y()) +
            static_cast<std::size_t>(c.y())) * static_cast<std::size_t>(dims_.z()) +
           static_cast<std::size_t>(c.z());
  }

  double max_distance_m_;
  double cell_m_;
  Eigen::Vector3d origin_;
  Eigen::Vector3i dims_;
  std::vector<Tri> tris_;
  std::vector<std::vector<int>> cells_;  // triangle indices per cell
};

}  // namespace apm::core
