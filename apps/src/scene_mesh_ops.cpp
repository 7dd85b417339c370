#include "scene_mesh_ops.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "apm/sim/mesh_primitives.hpp"

namespace apm::app {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// One pass of clustering at a given cell size.
core::TriangleMesh clusteredAt(const core::TriangleMesh& m, const Eigen::Vector3d& origin, double cell) {
  using Key = std::tuple<long, long, long>;
  std::map<Key, int> index;
  std::vector<int> of(m.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d q = (m.vertices[i].cast<double>() - origin) / cell;
    const Key key{std::lround(std::floor(q.x())), std::lround(std::floor(q.y())), std::lround(std::floor(q.z()))};
    const auto [it, fresh] = index.try_emplace(key, static_cast<int>(sum.size()));
    if (fresh) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    of[i] = it->second;
    sum[static_cast<std::size_t>(it->second)] += m.vertices[i].cast<double>();
    ++count[static_cast<std::size_t>(it->second)];
  }
  core::TriangleMesh out;
  for (std::size_t k = 0; k < sum.size(); ++k) out.vertices.push_back((sum[k] / static_cast<double>(count[k])).cast<float>());
  std::set<std::array<int, 3>> seen;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3i c(of[std::size_t(t[0])], of[std::size_t(t[1])], of[std::size_t(t[2])]);
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::array<int, 3> sorted{c[0], c[1], c[2]};
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) continue;
    out.triangles.push_back(c);
  }
  return out;
}

// Slab test: does the ray o + t d (t >= 0) meet the box before t_max?
bool rayMeetsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const core::Aabb& b, double t_max) {
  double lo = 0.0;
  double hi = t_max;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < b.min_m[i] || o[i] > b.max_m[i]) return false;
      continue;
    }
    double t0 = (b.min_m[i] - o[i]) / d[i];
    double t1 = (b.max_m[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  return true;
}

// Moller-Trumbore, two-sided; the ray's t of the hit or infinity.
double rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return kInf;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return kInf;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return kInf;
  const double t = e2.dot(q) / det;
  return t > 0.0 ? t : kInf;
}

}  // namespace

core::Aabb meshBounds(const core::TriangleMesh& mesh) {
  core::Aabb b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
               Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Eigen::Vector3f& v : mesh.vertices) b.extend(v.cast<double>());
  return b;
}

core::TriangleMesh worldBoxMesh(const sim::OrientedBox& box) {
  return sim::makeBoxMesh(box.size_m).transformed(box.T_W_B);
}

core::TriangleMesh clusteredMesh(const core::TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return mesh;
  const core::Aabb b = meshBounds(mesh);
  // A mesh of one repeated vertex has no size; any cell then merges it whole.
  for (double cell = std::max(b.size().norm() / 256.0, 1e-9);; cell *= 1.25) {
    core::TriangleMesh out = clusteredAt(mesh, b.min_m, cell);
    if (out.triangles.size() <= max_triangles) return out;
  }
}

std::vector<Eigen::Vector2d> convexHullXy(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower chain, left to right
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain, right to left
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  return hull;
}

std::vector<Eigen::Vector2d> footprintXy(const core::TriangleMesh& mesh) {
  std::vector<Eigen::Vector2d> p;
  p.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& v : mesh.vertices) p.emplace_back(v.x(), v.y());
  return convexHullXy(std::move(p));
}

BoundedMesh bounded(core::TriangleMesh mesh_W) {
  BoundedMesh m{std::move(mesh_W), {}};
  m.bounds_W = meshBounds(m.mesh_W);
  return m;
}

RayHit nearestRayHit(const std::vector<BoundedMesh>& meshes, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  RayHit best;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const BoundedMesh& m = meshes[i];
    if (!rayMeetsBox(o, d, m.bounds_W, best.t)) continue;
    const auto& v = m.mesh_W.vertices;
    for (const Eigen::Vector3i& tri : m.mesh_W.triangles) {
      const double t = rayTriangle(o, d, v[std::size_t(tri[0])].cast<double>(), v[std::size_t(tri[1])].cast<double>(),
                                   v[std::size_t(tri[2])].cast<double>());
      if (t < best.t) best = {t, static_cast<int>(i)};
    }
  }
  return best;
}

}  // namespace apm::app
