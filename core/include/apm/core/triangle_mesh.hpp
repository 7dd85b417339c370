#pragma once
// An indexed triangle mesh: scene geometry for rendering and collision, and the TSDF's surface.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apm::core {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside

  [[nodiscard]] bool empty() const { return triangles.empty(); }
  // Appends other's triangles (indices shifted).
  void append(const TriangleMesh& other);
  // Returns a copy with every vertex mapped by T (e.g. T_W_O: object -> world).
  [[nodiscard]] TriangleMesh transformed(const Eigen::Isometry3d& T) const;
};

}  // namespace apm::core
