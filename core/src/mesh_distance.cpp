#include "apm/core/mesh_distance.hpp"

#include <algorithm>
#include <cmath>

namespace apm::core {

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

MeshDistance::MeshDistance(const TriangleMesh& mesh_W, const Aabb& region_W,
                           double max_distance_m, double cell_m)
    : max_distance_m_(max_distance_m), cell_m_(cell_m) {
  const Aabb grown = region_W.inflated(Eigen::Vector3d::Constant(max_distance_m));
  origin_ = grown.min_m;
  const Eigen::Vector3d extent = grown.size() / cell_m_;
  dims_ = Eigen::Vector3i(std::max(1, static_cast<int>(std::ceil(extent.x()))),
                          std::max(1, static_cast<int>(std::ceil(extent.y()))),
                          std::max(1, static_cast<int>(std::ceil(extent.z()))));
  cells_.resize(static_cast<std::size_t>(dims_.prod()));
  for (const auto& t : mesh_W.triangles) {
    const Tri tri{mesh_W.vertices[static_cast<std::size_t>(t.x())].cast<double>(),
                  mesh_W.vertices[static_cast<std::size_t>(t.y())].cast<double>(),
                  mesh_W.vertices[static_cast<std::size_t>(t.z())].cast<double>()};
    const Eigen::Vector3d lo = tri.a.cwiseMin(tri.b).cwiseMin(tri.c);
    const Eigen::Vector3d hi = tri.a.cwiseMax(tri.b).cwiseMax(tri.c);
    if ((hi.array() < grown.min_m.array()).any() || (lo.array() > grown.max_m.array()).any())
      continue;
    const int id = static_cast<int>(tris_.size());
    tris_.push_back(tri);
    // Conservative binning: every cell the triangle's bounds overlap.
    const Eigen::Vector3i c0 = cellOf(lo).cwiseMax(Eigen::Vector3i::Zero());
    const Eigen::Vector3i c1 = cellOf(hi).cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int x = c0.x(); x <= c1.x(); ++x)
      for (int y = c0.y(); y <= c1.y(); ++y)
        for (int z = c0.z(); z <= c1.z(); ++z) cells_[cellIndex({x, y, z})].push_back(id);
  }
}

Eigen::Vector3i MeshDistance::cellOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = (p - origin_) / cell_m_;
  return Eigen::Vector3i(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
                         static_cast<int>(std::floor(g.z())));
}

double MeshDistance::distance(const Eigen::Vector3d& p_W) const {
  const int reach = static_cast<int>(std::ceil(max_distance_m_ / cell_m_));
  const Eigen::Vector3i c = cellOf(p_W);
  double best = max_distance_m_;
  std::vector<char> seen(tris_.size(), 0);
  for (int dx = -reach; dx <= reach; ++dx)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dz = -reach; dz <= reach; ++dz) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if (!inGrid(n)) continue;
        for (const int id : cells_[cellIndex(n)]) {
          if (seen[static_cast<std::size_t>(id)]) continue;
          seen[static_cast<std::size_t>(id)] = 1;
          const Tri& t = tris_[static_cast<std::size_t>(id)];
          best = std::min(best, (closestPointOnTriangle(p_W, t.a, t.b, t.c) - p_W).norm());
        }
      }
  return best;
}

}  // namespace apm::core
