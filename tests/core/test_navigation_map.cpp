#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "analytic_depth.hpp"
#include "apm/core/navigation_map.hpp"

namespace apm::core {
namespace {

using test::AnalyticScene;
using test::lookAt;

// Slow reference for NavigationMap::integrate: the documented rules written out plainly (a
// textbook Amanatides-Woo walk with coordinate bounds checks, a full per-image mark grid with
// "hit wins", and a full sweep to apply the marks). The fast path must match it exactly.
struct RefMap {
  NavigationMap::Config cfg;
  int nxy, nz;
  Eigen::Vector3d origin;
  std::vector<float> lo;
  std::vector<std::uint8_t> floor_seen;
  std::vector<std::uint8_t> mark;  // per image: 0 none, 1 miss, 2 hit
  explicit RefMap(const NavigationMap::Config& c) : cfg(c), nxy(c.cellsXY()), nz(c.cellsZ()) {
    const double half = 0.5 * nxy * cfg.cell_m;
    origin = {cfg.centre_W.x() - half, cfg.centre_W.y() - half, cfg.min_z_m};
    lo.assign(std::size_t(nxy) * std::size_t(nxy) * std::size_t(nz), 0.0f);
    mark.assign(lo.size(), 0);
    floor_seen.assign(std::size_t(nxy) * std::size_t(nxy), 0);
  }
  std::size_t index(int ix, int iy, int iz) const {
    return (std::size_t(iy) * std::size_t(nxy) + std::size_t(ix)) * std::size_t(nz) + std::size_t(iz);
  }
  // Amanatides-Woo over the segment clipped to the grid box; visit(voxel, is_end).
  template <class Visit>
  void walk(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, Visit&& visit) {
    const Eigen::Vector3d scale(cfg.cell_m, cfg.cell_m, cfg.voxel_z_m);
    const Eigen::Vector3d g0 = (from_W - origin).cwiseQuotient(scale);
    const Eigen::Vector3d g1 = (to_W - origin).cwiseQuotient(scale);
    const Eigen::Vector3d dir = g1 - g0;
    const Eigen::Vector3i n(nxy, nxy, nz);
    double t_enter = 0.0, t_exit = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (dir[a] == 0.0) {
        if (g0[a] < 0.0 || g0[a] >= n[a]) return;
        continue;
      }
      double ta = (0.0 - g0[a]) / dir[a], tb = (n[a] - g0[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t_enter = std::max(t_enter, ta);
      t_exit = std::min(t_exit, tb);
    }
    if (t_enter > t_exit) return;
    const Eigen::Vector3d p = g0 + t_enter * dir;
    Eigen::Vector3i v, step;
    Eigen::Vector3d t_max, t_delta;
    for (int a = 0; a < 3; ++a) {
      v[a] = std::clamp(static_cast<int>(std::floor(p[a])), 0, n[a] - 1);
      if (dir[a] > 0.0) {
        step[a] = 1; t_delta[a] = 1.0 / dir[a]; t_max[a] = t_enter + (v[a] + 1 - p[a]) / dir[a];
      } else if (dir[a] < 0.0) {
        step[a] = -1; t_delta[a] = -1.0 / dir[a]; t_max[a] = t_enter + (v[a] - p[a]) / dir[a];
      } else {
        step[a] = 0; t_delta[a] = t_max[a] = std::numeric_limits<double>::infinity();
      }
    }
    bool end_inside = t_exit >= 1.0;
    Eigen::Vector3i e(-1, -1, -1);
    if (end_inside)
      for (int a = 0; a < 3; ++a) {
        e[a] = static_cast<int>(std::floor(g1[a]));
        if (e[a] < 0 || e[a] >= n[a]) end_inside = false;
      }
    for (int s = 0; s < n.sum() + 3; ++s) {
      if (end_inside && v == e) { visit(v, true); return; }
      visit(v, false);
      int a = 0;
      if (t_max[1] < t_max[a]) a = 1;
      if (t_max[2] < t_max[a]) a = 2;
      if (t_max[a] > t_exit) return;
      v[a] += step[a];
      if (v[a] < 0 || v[a] >= n[a]) return;
      t_max[a] += t_delta[a];
    }
  }
  void touch(const Eigen::Vector3i& c, std::uint8_t m) {
    auto& k = mark[index(c.x(), c.y(), c.z())];
    k = std::max(k, m);
  }
  void trace(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool end_is_hit) {
    walk(a, b, [&](const Eigen::Vector3i& c, bool is_end) {
      if (!is_end) touch(c, 1);
      else if (end_is_hit) touch(c, 2);
    });
  }
  void integrate(const DepthImage& depth, const CameraIntrinsics& in, const Eigen::Isometry3d& T) {
    const Eigen::Vector3d o = T.translation();
    const Eigen::Matrix3d R = T.linear();
    const int s = cfg.pixel_stride;
    const int cols = (depth.width_px + s - 1) / s, rows = (depth.height_px + s - 1) / s;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<Eigen::Vector3f> ends(std::size_t(cols) * std::size_t(rows), Eigen::Vector3f::Constant(nan));
    for (int v = 0; v < depth.height_px; v += s)
      for (int u = 0; u < depth.width_px; u += s) {
        const double d = depth.at(u, v);
        if (!(d > 0.0) || !std::isfinite(d)) continue;
        const Eigen::Vector3d ray = R * in.pixelRay(u, v);
        if (d * ray.norm() > cfg.max_range_m) {
          trace(o, o + ray * (cfg.max_range_m / ray.norm()), false);
          continue;
        }
        const Eigen::Vector3d p = o + d * ray;
        if (p.z() < cfg.floor_max_z_m) {
          const Eigen::Vector2d g = (p.head<2>() - origin.head<2>()) / cfg.cell_m;
          const int ix = int(std::floor(g.x())), iy = int(std::floor(g.y()));
          if (ix >= 0 && iy >= 0 && ix < nxy && iy < nxy) floor_seen[std::size_t(iy) * std::size_t(nxy) + std::size_t(ix)] = 1;
          trace(o, p, false);
        } else {
          trace(o, p, true);
          ends[std::size_t(v / s) * std::size_t(cols) + std::size_t(u / s)] = p.cast<float>();
        }
      }
    if (cfg.surface_fill_max_gap_m > 0.0) {
      const double gap2 = cfg.surface_fill_max_gap_m * cfg.surface_fill_max_gap_m;
      auto line = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
        if (!a.allFinite() || !b.allFinite() || (a - b).cast<double>().squaredNorm() > gap2) return;
        walk(a.cast<double>(), b.cast<double>(), [&](const Eigen::Vector3i& c, bool) { touch(c, 2); });
      };
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          const auto& a = ends[std::size_t(r) * std::size_t(cols) + std::size_t(c)];
          if (c + 1 < cols) line(a, ends[std::size_t(r) * std::size_t(cols) + std::size_t(c + 1)]);
          if (r + 1 < rows) line(a, ends[std::size_t(r + 1) * std::size_t(cols) + std::size_t(c)]);
        }
    }
    for (std::size_t i = 0; i < lo.size(); ++i) {
      if (mark[i] == 0) continue;
      lo[i] = std::clamp(lo[i] + (mark[i] == 2 ? cfg.log_odds_hit : cfg.log_odds_miss), cfg.log_odds_min, cfg.log_odds_max);
      mark[i] = 0;
    }
  }

  // The documented projection.
  OccupancyGrid grid() const {
    OccupancyGrid out(nxy, nxy, cfg.cell_m, origin.head<2>());
    for (int iy = 0; iy < nxy; ++iy)
      for (int ix = 0; ix < nxy; ++ix) {
        bool occupied = false, any = false, all_free = true;
        for (int iz = 0; iz < nz; ++iz) {
          const double zc = origin.z() + (iz + 0.5) * cfg.voxel_z_m;
          if (zc < cfg.min_obstacle_z_m || zc > cfg.max_obstacle_z_m) continue;
          any = true;
          const float l = lo[index(ix, iy, iz)];
          if (l > cfg.occupied_log_odds) occupied = true;
          if (!(l < cfg.free_log_odds)) all_free = false;
        }
        const bool floor = floor_seen[std::size_t(iy) * std::size_t(nxy) + std::size_t(ix)] != 0;
        out.set(ix, iy, occupied ? CellState::Occupied
                                 : (floor || (any && all_free)) ? CellState::Free : CellState::Unknown);
      }
    return out;
  }
};

TEST(OccupancyGrid, WorldCellHelpersAndInflation) {
  OccupancyGrid g(100, 100, 0.08, {-4.0, -4.0}, CellState::Free);
  EXPECT_EQ(g.worldToCell({0.0, 0.0}), Eigen::Vector2i(50, 50));
  EXPECT_EQ(g.worldToCell({-4.0, -3.93}), Eigen::Vector2i(0, 0));
  EXPECT_TRUE(g.cellCentre_W(50, 50).isApprox(Eigen::Vector2d(0.04, 0.04)));
  EXPECT_EQ(g.at(-1, 0), CellState::Unknown);
  g.set(50, 50, CellState::Occupied);
  const OccupancyGrid inf = g.inflated(0.32);  // 4 cells
  EXPECT_EQ(inf.at(54, 50), CellState::Occupied);
  EXPECT_EQ(inf.at(55, 50), CellState::Free);
  EXPECT_EQ(inf.at(53, 53), CellState::Free);  // sqrt(18) > 4
  EXPECT_EQ(inf.at(52, 53), CellState::Occupied);
  EXPECT_EQ(g.count(CellState::Occupied), 1u);
  EXPECT_THROW(OccupancyGrid(0, 1, 0.1, {0, 0}), std::invalid_argument);
}

TEST(NavigationMap, ConfigDefaults) {
  const NavigationMap::Config c;
  EXPECT_EQ(c.cellsXY(), 100);
  EXPECT_EQ(c.cellsZ(), 25);
  EXPECT_TRUE(c.validate().empty());
  NavigationMap::Config bad;
  bad.pixel_stride = 0;
  EXPECT_NE(bad.validate().find("pixel_stride"), std::string::npos);
  EXPECT_THROW(NavigationMap{bad}, std::invalid_argument);
  const NavigationMap map;
  const OccupancyGrid g = map.grid();
  EXPECT_EQ(g.width(), 100);
  EXPECT_EQ(g.count(CellState::Unknown), 10000u);
}

TEST(NavigationMap, FloorAndBoxGiveOccupiedFreeAndUnknownShadow) {
  AnalyticScene scene;
  scene.floor = true;
  const Aabb box{{0.02, -0.29, 0.0}, {0.38, 0.29, 0.6}};  // edges off the cell boundaries
  scene.boxes.push_back(box);
  const auto in = test::intrinsics320();
  const auto T = lookAt({-1.5, 0.0, 1.1}, {0.5, 0.0, 0.0});
  NavigationMap map;
  map.integrate(scene.render(in, T), in, T);
  const OccupancyGrid g = map.grid();
  // The whole footprint of the box (its top is seen from above).
  for (double x = 0.04; x < 0.4; x += 0.08)
    for (double y = -0.26; y < 0.3; y += 0.08)
      EXPECT_EQ(g.atWorld({x, y}), CellState::Occupied) << x << "," << y;
  // Seen floor in front of the box.
  for (double x = -0.6; x < -0.1; x += 0.08)
    for (double y = -0.2; y < 0.2; y += 0.08) EXPECT_EQ(g.atWorld({x, y}), CellState::Free) << x << "," << y;
  // The shadow behind the box (rays over its top edge meet the floor only at x ~ 2.7).
  for (double x = 0.55; x < 1.8; x += 0.08)
    for (double y = -0.15; y < 0.15; y += 0.08)
      EXPECT_EQ(g.atWorld({x, y}), CellState::Unknown) << x << "," << y;
  // Floor beyond the shadow, in range.
  EXPECT_EQ(g.atWorld({2.8, 0.0}), CellState::Free);
  // Behind the camera: never seen.
  EXPECT_EQ(g.atWorld({-3.0, 0.0}), CellState::Unknown);
  EXPECT_EQ(g.count(CellState::Occupied), 5u * 8u);  // 0.4 x 0.6 m -> 5 x 7.5 cells, no spill
}

TEST(NavigationMap, RaysUnderATableDoNotClearIt) {
  AnalyticScene scene;
  scene.floor = true;
  const Aabb top{{0.5, -0.4, 0.70}, {1.3, 0.4, 0.74}};  // a table top without legs
  scene.boxes.push_back(top);
  const auto in = test::intrinsics320();
  NavigationMap map;
  // Views from two sides at 1.1 m, and a low view that sees the floor under the table.
  for (const auto& T : {lookAt({-1.0, 0.0, 1.1}, {0.9, 0.0, 0.4}), lookAt({0.9, -2.0, 1.1}, {0.9, 0.0, 0.4}),
                        lookAt({-1.2, 0.1, 0.3}, {0.9, 0.0, 0.1})})
    map.integrate(scene.render(in, T), in, T);
  const OccupancyGrid g = map.grid();
  int occupied = 0, cells = 0;
  for (double x = 0.54; x < 1.3; x += 0.08)
    for (double y = -0.36; y < 0.4; y += 0.08) {
      ++cells;
      if (g.atWorld({x, y}) == CellState::Occupied) ++occupied;
      else ADD_FAILURE() << "not occupied: " << x << "," << y << " state " << int(g.atWorld({x, y}));
    }
  EXPECT_EQ(occupied, cells);
  // The floor under the table was seen (the low view), yet the cells stay Occupied.
  const Eigen::Vector2i c = g.worldToCell({0.8, 0.0});
  EXPECT_TRUE(map.floorSeen(c.x(), c.y()));
}

TEST(NavigationMap, MarkFreeAndFarReadings) {
  NavigationMap map;
  map.markFree({1.0, 1.0}, 0.3);
  const OccupancyGrid g = map.grid();
  EXPECT_EQ(g.atWorld({1.0, 1.0}), CellState::Free);
  EXPECT_EQ(g.atWorld({1.25, 1.0}), CellState::Free);
  EXPECT_EQ(g.atWorld({1.45, 1.0}), CellState::Unknown);
  // A wall beyond max range: only cleared space, never a hit; zero readings clear nothing.
  AnalyticScene scene;
  scene.boxes.push_back({{5.5, -3.0, 0.0}, {5.6, 3.0, 2.0}});
  const auto in = test::intrinsics320();
  const auto T = lookAt({0.0, 0.0, 1.0}, {5.0, 0.0, 1.0});
  NavigationMap far_map;
  far_map.integrate(scene.render(in, T), in, T);
  EXPECT_EQ(far_map.grid().count(CellState::Occupied), 0u);
  NavigationMap::Config cfg;
  NavigationMap zero_map(cfg);
  zero_map.integrate(DepthImage(in.width_px, in.height_px), in, T);
  EXPECT_EQ(zero_map.grid().count(CellState::Unknown), 10000u);
}

// Fast path against the reference: several frames (rendered analytically, a table scene seen
// from around it, one view from outside the grid, one with readings beyond max range), with
// default and non-default configs (off-centre grid, pixel stride 1, no surface fill).
TEST(NavigationMap, FastIntegrateMatchesSlowReference) {
  constexpr float kLogOddsTol = 1e-6f;
  AnalyticScene scene;
  scene.floor = true;
  scene.far_m = 6.0;
  scene.boxes.push_back({{-0.6, -0.4, 0.71}, {0.6, 0.4, 0.75}});      // table top
  scene.boxes.push_back({{-0.05, -0.03, 0.75}, {0.05, 0.03, 0.93}});  // objects on it
  scene.boxes.push_back({{0.06, 0.04, 0.75}, {0.12, 0.12, 0.85}});
  scene.boxes.push_back({{2.5, -3.0, 0.0}, {2.6, 3.0, 1.9}});         // a wall
  scene.spheres.push_back({{0.07, -0.08, 0.785}, 0.035});
  const auto in = test::intrinsics320();
  std::vector<Eigen::Isometry3d> views;
  for (const double az : {std::numbers::pi, 0.6 * std::numbers::pi, -0.7 * std::numbers::pi, 0.2 * std::numbers::pi})
    views.push_back(lookAt({2.0 * std::cos(az), 2.0 * std::sin(az), 1.1}, {0.0, 0.0, 0.85}));
  views.push_back(lookAt({-1.5, 0.0, 1.1}, {0.5, 0.0, 0.0}));   // camera on cell boundaries
  views.push_back(lookAt({-4.6, 0.3, 2.3}, {0.0, 0.0, 0.5}));   // camera outside the grid
  views.push_back(lookAt({-1.2, 0.1, 0.3}, {2.0, 0.0, 0.4}));   // low, far readings
  std::vector<NavigationMap::Config> configs(4);
  configs[1].centre_W = {0.37, -0.21};
  configs[1].max_range_m = 3.0;
  configs[2].pixel_stride = 1;
  configs[3].surface_fill_max_gap_m = 0.0;
  configs[3].voxel_z_m = 0.05;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    NavigationMap fast(configs[k]);
    fast.markFree({-2.0, 0.0}, 0.3);
    for (const auto& T : views) fast.integrate(scene.render(in, T), in, T);
    // markFree on the reference: the documented rule, applied before the frames.
    RefMap ref(configs[k]);
    for (int iy = 0; iy < ref.nxy; ++iy)
      for (int ix = 0; ix < ref.nxy; ++ix) {
        const Eigen::Vector2d c = ref.origin.head<2>() + configs[k].cell_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        if ((c - Eigen::Vector2d(-2.0, 0.0)).squaredNorm() > 0.09) continue;
        ref.floor_seen[std::size_t(iy) * std::size_t(ref.nxy) + std::size_t(ix)] = 1;
        for (int iz = 0; iz < ref.nz; ++iz) {
          const double zc = ref.origin.z() + (iz + 0.5) * configs[k].voxel_z_m;
          if (zc >= configs[k].min_obstacle_z_m && zc <= configs[k].max_obstacle_z_m)
            ref.lo[ref.index(ix, iy, iz)] = configs[k].log_odds_min;
        }
      }
    for (const auto& T : views) ref.integrate(scene.render(in, T), in, T);
    ASSERT_EQ(fast.nz(), ref.nz);
    std::size_t differ = 0, observed = 0;
    for (int iy = 0; iy < ref.nxy; ++iy)
      for (int ix = 0; ix < ref.nxy; ++ix) {
        EXPECT_EQ(fast.floorSeen(ix, iy), ref.floor_seen[std::size_t(iy) * std::size_t(ref.nxy) + std::size_t(ix)] != 0);
        for (int iz = 0; iz < ref.nz; ++iz) {
          const float r = ref.lo[ref.index(ix, iy, iz)];
          if (r != 0.0f) ++observed;
          if (!(std::abs(fast.logOdds(ix, iy, iz) - r) <= kLogOddsTol)) ++differ;
        }
      }
    EXPECT_EQ(differ, 0u) << "config " << k;
    EXPECT_GT(observed, 10000u) << "config " << k;
    const OccupancyGrid gf = fast.grid(), gr = ref.grid();
    ASSERT_EQ(gf.cells().size(), gr.cells().size());
    std::size_t cells_differ = 0;
    for (std::size_t i = 0; i < gr.cells().size(); ++i) cells_differ += gf.cells()[i] != gr.cells()[i];
    EXPECT_EQ(cells_differ, 0u) << "config " << k;
    EXPECT_GT(gr.count(CellState::Occupied), 10u);
    EXPECT_GT(gr.count(CellState::Free), 1000u);
  }
}

}  // namespace
}  // namespace apm::core
