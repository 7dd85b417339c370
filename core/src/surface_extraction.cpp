#include "apm/core/surface_extraction.hpp"

#include <array>
#include <cstdint>

namespace apm::core {

namespace {

// Corner c of a cell is at offset (c >> 2, (c >> 1) & 1, c & 1); the 12 cell edges join corners
// that differ in one bit.
constexpr std::array<std::array<int, 2>, 12> kCellEdges = {{{0, 4}, {1, 5}, {2, 6}, {3, 7},
                                                            {0, 2}, {1, 3}, {4, 6}, {5, 7},
                                                            {0, 1}, {2, 3}, {4, 5}, {6, 7}}};

Eigen::Vector3d cornerOffset(int c) { return {double(c >> 2), double((c >> 1) & 1), double(c & 1)}; }

}  // namespace

TriangleMesh extractSurfaceMesh(const TsdfVolume& volume) {
  TriangleMesh mesh;
  const int r = volume.resolution();
  if (r < 2) return mesh;
  const int rc = r - 1;  // cells per axis
  const auto cellIndex = [rc](int i, int j, int k) {
    return (static_cast<std::size_t>(i) * static_cast<std::size_t>(rc) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(rc) + static_cast<std::size_t>(k);
  };
  std::vector<int> cell_vertex(static_cast<std::size_t>(rc) * static_cast<std::size_t>(rc) *
                                   static_cast<std::size_t>(rc), -1);
  const double voxel = volume.voxelSize_m();
  const Eigen::Vector3d& origin = volume.origin_W();

  for (int i = 0; i < rc; ++i) {
    for (int j = 0; j < rc; ++j) {
      for (int k = 0; k < rc; ++k) {
        std::array<float, 8> f{};
        int mask = 0;
        bool ok = true;
        for (int c = 0; c < 8 && ok; ++c) {
          const int ii = i + (c >> 2), jj = j + ((c >> 1) & 1), kk = k + (c & 1);
          if (!volume.observed(ii, jj, kk)) {
            ok = false;
            break;
          }
          f[static_cast<std::size_t>(c)] = volume.tsdf(ii, jj, kk);
          if (f[static_cast<std::size_t>(c)] < 0.0f) mask |= 1 << c;
        }
        if (!ok || mask == 0 || mask == 255) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (const auto& e : kCellEdges) {
          const bool n0 = (mask >> e[0]) & 1, n1 = (mask >> e[1]) & 1;
          if (n0 == n1) continue;
          const double f0 = f[static_cast<std::size_t>(e[0])], f1 = f[static_cast<std::size_t>(e[1])];
          const double t = f0 / (f0 - f1);
          sum += cornerOffset(e[0]) + t * (cornerOffset(e[1]) - cornerOffset(e[0]));
          ++count;
        }
        const Eigen::Vector3d local = sum / count;
        const Eigen::Vector3d p =
            origin + voxel * (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) + local);
        cell_vertex[cellIndex(i, j, k)] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(p.cast<float>());
      }
    }
  }

  // One quad per sign-changing voxel edge, joining the 4 cells that share it.
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) {
      for (int k = 0; k < r; ++k) {
        if (!volume.observed(i, j, k)) continue;
        const Eigen::Vector3i p(i, j, k);
        const bool neg0 = volume.tsdf(i, j, k) < 0.0f;
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3i q = p;
          q[a] += 1;
          if (q[a] >= r || !volume.observed(q.x(), q.y(), q.z())) continue;
          const bool neg1 = volume.tsdf(q.x(), q.y(), q.z()) < 0.0f;
          if (neg0 == neg1) continue;
          const int b = (a + 1) % 3, c = (a + 2) % 3;
          if (p[b] < 1 || p[c] < 1 || p[b] >= rc || p[c] >= rc || p[a] >= rc) continue;
          std::array<int, 4> ids{};
          bool ok = true;
          // (b, c) offsets (-1,-1), (0,-1), (0,0), (-1,0): counter-clockwise seen from +a.
          const std::array<std::array<int, 2>, 4> offs = {{{-1, -1}, {0, -1}, {0, 0}, {-1, 0}}};
          for (std::size_t n = 0; n < 4 && ok; ++n) {
            Eigen::Vector3i m = p;
            m[b] += offs[n][0];
            m[c] += offs[n][1];
            ids[n] = cell_vertex[cellIndex(m.x(), m.y(), m.z())];
            ok = ids[n] >= 0;
          }
          if (!ok) continue;
          if (!neg0) std::swap(ids[1], ids[3]);  // outside at p: the normal points to -a
          mesh.triangles.emplace_back(ids[0], ids[1], ids[2]);
          mesh.triangles.emplace_back(ids[0], ids[2], ids[3]);
        }
      }
    }
  }
  return mesh;
}

PointCloud extractSurfacePoints(const TsdfVolume& volume) {
  PointCloud cloud;
  const int r = volume.resolution();
  const double voxel = volume.voxelSize_m();
  const Eigen::Vector3d& origin = volume.origin_W();
  const auto gradient = [&](const Eigen::Vector3i& p) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double f = volume.tsdf(p.x(), p.y(), p.z());
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3i lo = p, hi = p;
      lo[a] -= 1;
      hi[a] += 1;
      const bool has_lo = volume.inBounds(lo.x(), lo.y(), lo.z()) && volume.observed(lo.x(), lo.y(), lo.z());
      const bool has_hi = volume.inBounds(hi.x(), hi.y(), hi.z()) && volume.observed(hi.x(), hi.y(), hi.z());
      if (has_lo && has_hi)
        g[a] = 0.5 * (volume.tsdf(hi.x(), hi.y(), hi.z()) - volume.tsdf(lo.x(), lo.y(), lo.z()));
      else if (has_hi)
        g[a] = volume.tsdf(hi.x(), hi.y(), hi.z()) - f;
      else if (has_lo)
        g[a] = f - volume.tsdf(lo.x(), lo.y(), lo.z());
    }
    return g;
  };
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) {
      for (int k = 0; k < r; ++k) {
        if (!volume.observed(i, j, k)) continue;
        const Eigen::Vector3i p(i, j, k);
        const double f0 = volume.tsdf(i, j, k);
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3i q = p;
          q[a] += 1;
          if (q[a] >= r || !volume.observed(q.x(), q.y(), q.z())) continue;
          const double f1 = volume.tsdf(q.x(), q.y(), q.z());
          if ((f0 < 0.0) == (f1 < 0.0)) continue;
          const double t = f0 / (f0 - f1);
          Eigen::Vector3d g = (1.0 - t) * gradient(p) + t * gradient(q);
          if (g.squaredNorm() == 0.0) g = Eigen::Vector3d::Unit(a) * (f1 - f0);
          Eigen::Vector3d x = Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          x[a] += t;
          cloud.points.push_back((origin + voxel * x).cast<float>());
          cloud.normals.push_back(g.normalized().cast<float>());
        }
      }
    }
  }
  return cloud;
}

}  // namespace apm::core
