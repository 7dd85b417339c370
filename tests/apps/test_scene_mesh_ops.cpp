// The scene preview's mesh geometry against slow obvious references on seeded random input: the
// nearest ray hit equals a brute force over every triangle (its own plane-and-edges test, no
// bounds); the xy hull equals the brute-force hull (edges with every other point on their left),
// counter-clockwise and convex, and holds every point; clustering keeps within its budget, within
// the mesh's bounds and keeps a well-formed mesh; a box mesh has the box's corners.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "../../apps/src/scene_mesh_ops.hpp"
#include "apm/core/random.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm::app {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d uniform3(core::Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

// `count` triangles with corners in a random 0.4 m cube somewhere in [-1, 1]^3.
core::TriangleMesh randomMesh(core::Rng& rng, int count) {
  core::TriangleMesh m;
  const Eigen::Vector3d centre = uniform3(rng, -1.0, 1.0);
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < 3; ++k) m.vertices.push_back((centre + uniform3(rng, -0.2, 0.2)).cast<float>());
    m.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  return m;
}

// The reference: the ray meets the triangle's plane at t, and that point lies on the inner side
// of all three edges (either winding).
double referenceT(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double along = n.dot(d);
  if (std::abs(along) < 1e-14) return kInf;
  const double t = n.dot(a - o) / along;
  if (!(t > 0.0)) return kInf;
  const Eigen::Vector3d p = o + t * d;
  const double sa = n.dot((b - a).cross(p - a));
  const double sb = n.dot((c - b).cross(p - b));
  const double sc = n.dot((a - c).cross(p - c));
  return (sa >= 0 && sb >= 0 && sc >= 0) || (sa <= 0 && sb <= 0 && sc <= 0) ? t : kInf;
}

RayHit bruteForce(const std::vector<BoundedMesh>& meshes, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  RayHit best;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const auto& v = meshes[i].mesh_W.vertices;
    for (const Eigen::Vector3i& t : meshes[i].mesh_W.triangles) {
      const double hit = referenceT(o, d, v[std::size_t(t[0])].cast<double>(), v[std::size_t(t[1])].cast<double>(),
                                    v[std::size_t(t[2])].cast<double>());
      if (hit < best.t) best = {hit, static_cast<int>(i)};
    }
  }
  return best;
}

TEST(SceneMeshOps, TheNearestRayHitIsTheBruteForcesOverEveryTriangle) {
  core::Rng rng(20261217);
  std::vector<BoundedMesh> meshes;
  for (int i = 0; i < 6; ++i) meshes.push_back(bounded(randomMesh(rng, 40)));
  int hits = 0;
  int axis_aligned = 0;
  for (int ray = 0; ray < 3000; ++ray) {
    const Eigen::Vector3d o = uniform3(rng, -2.0, 2.0);
    // Aimed at a random mesh's box (most rays hit something); every tenth along an axis, where
    // the slab test takes its parallel branch.
    const BoundedMesh& aim = meshes[std::size_t(rng.uniformInt(0, 5))];
    Eigen::Vector3d d = aim.bounds_W.center() + uniform3(rng, -0.2, 0.2) - o;
    if (ray % 10 == 0) {
      const int axis = static_cast<int>(rng.uniformInt(0, 2));
      const double sign = d[axis] < 0 ? -1.0 : 1.0;
      d = Eigen::Vector3d::Zero();
      d[axis] = sign * rng.uniform(0.5, 2.0);
      ++axis_aligned;
    }
    const RayHit got = nearestRayHit(meshes, o, d);
    const RayHit want = bruteForce(meshes, o, d);
    ASSERT_EQ(got.mesh, want.mesh) << "ray " << ray;
    if (want.mesh < 0) {
      EXPECT_EQ(got.t, kInf);
      continue;
    }
    ++hits;
    EXPECT_NEAR(got.t, want.t, 1e-9 * std::max(1.0, want.t)) << "ray " << ray;
  }
  EXPECT_GT(hits, 1000);  // the comparison covers hits, not only misses
  EXPECT_GT(axis_aligned, 0);
}

TEST(SceneMeshOps, ARayPointingAwayOrAtNothingHitsNothing) {
  std::vector<BoundedMesh> meshes{bounded(sim::makeBoxMesh(Eigen::Vector3d::Ones()))};
  const Eigen::Vector3d o(3.0, 0.1, 0.2);
  EXPECT_EQ(nearestRayHit(meshes, o, Eigen::Vector3d::UnitX()).mesh, -1);   // away
  EXPECT_EQ(nearestRayHit(meshes, o, Eigen::Vector3d::UnitZ()).mesh, -1);   // past
  EXPECT_EQ(nearestRayHit({}, o, -Eigen::Vector3d::UnitX()).mesh, -1);      // no meshes
  const RayHit front = nearestRayHit(meshes, o, -Eigen::Vector3d::UnitX());
  EXPECT_EQ(front.mesh, 0);
  EXPECT_NEAR(front.t, 2.5, 1e-12);  // the face at x = 0.5
  const RayHit inside = nearestRayHit(meshes, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  EXPECT_NEAR(inside.t, 0.5, 1e-12);  // two-sided: from inside too
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// The reference hull's edges: i -> j with every other point strictly on its left (random points
// have no three on a line).
std::set<std::pair<int, int>> bruteForceHullEdges(const std::vector<Eigen::Vector2d>& p) {
  std::set<std::pair<int, int>> edges;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      bool all_left = true;
      for (int k = 0; k < n && all_left; ++k)
        if (k != i && k != j) all_left = cross(p[std::size_t(i)], p[std::size_t(j)], p[std::size_t(k)]) > 0.0;
      if (all_left) edges.emplace(i, j);
    }
  return edges;
}

int indexOf(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& q) {
  const auto it = std::find(points.begin(), points.end(), q);
  return it == points.end() ? -1 : static_cast<int>(it - points.begin());
}

TEST(SceneMeshOps, TheHullIsTheBruteForceHullCounterClockwiseAndHoldsEveryPoint) {
  core::Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = static_cast<int>(rng.uniformInt(3, 60));
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < n; ++i) points.emplace_back(rng.normal(), rng.uniform(-1.0, 1.0));
    const std::vector<Eigen::Vector2d> hull = convexHullXy(points);
    const std::set<std::pair<int, int>> want = bruteForceHullEdges(points);
    ASSERT_EQ(hull.size(), want.size()) << "trial " << trial;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d& a = hull[i];
      const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
      EXPECT_TRUE(want.count({indexOf(points, a), indexOf(points, b)})) << "trial " << trial << " edge " << i;
      EXPECT_GT(cross(a, b, hull[(i + 2) % hull.size()]), 0.0) << "convex, counter-clockwise";
      for (const Eigen::Vector2d& q : points) EXPECT_GE(cross(a, b, q), -1e-12) << "holds every point";
    }
    const auto least = std::min_element(points.begin(), points.end(), [](const auto& a, const auto& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    EXPECT_EQ(hull.front(), *least);
  }
}

TEST(SceneMeshOps, TheHullDropsRepeatedAndCollinearPointsAndDegenerateInputStaysSmall) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {1, 1}, {0.5, 0.5}, {0, 0.5}};
  const std::vector<Eigen::Vector2d> want{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(convexHullXy(square), want);
  const std::vector<Eigen::Vector2d> line{{2, 2}, {0, 0}, {1, 1}, {3, 3}};
  EXPECT_EQ(convexHullXy(line), (std::vector<Eigen::Vector2d>{{0, 0}, {3, 3}}));
  EXPECT_EQ(convexHullXy({{1, 2}, {1, 2}}), (std::vector<Eigen::Vector2d>{{1, 2}}));
  EXPECT_TRUE(convexHullXy({}).empty());
  // A mesh's footprint is the hull of its vertices' xy: a unit box's is its four corners.
  EXPECT_EQ(footprintXy(sim::makeBoxMesh(Eigen::Vector3d::Ones())).size(), 4u);
}

void expectWellFormed(const core::TriangleMesh& m) {
  std::set<std::array<int, 3>> seen;
  for (const Eigen::Vector3i& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(t[k], 0);
      EXPECT_LT(std::size_t(t[k]), m.vertices.size());
    }
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << "collapsed";
    std::array<int, 3> sorted{t[0], t[1], t[2]};
    std::sort(sorted.begin(), sorted.end());
    EXPECT_TRUE(seen.insert(sorted).second) << "repeated";
  }
}

TEST(SceneMeshOps, ClusteringKeepsWithinItsBudgetAndTheBoundsAndLeavesSmallMeshesAlone) {
  const core::TriangleMesh sphere = sim::makeSphereMesh(0.1, 48);
  ASSERT_GT(sphere.triangles.size(), 2000u);
  const core::Aabb bounds = meshBounds(sphere);
  for (const std::size_t budget : {std::size_t{1000}, std::size_t{200}, std::size_t{12}, std::size_t{0}}) {
    const core::TriangleMesh coarse = clusteredMesh(sphere, budget);
    EXPECT_LE(coarse.triangles.size(), budget);
    if (budget >= 12) {
      EXPECT_GE(coarse.triangles.size(), 4u) << "still a solid at budget " << budget;
    }
    expectWellFormed(coarse);
    // Every vertex is a mean of the sphere's: inside its bounds (float rounding aside).
    for (const Eigen::Vector3f& v : coarse.vertices)
      EXPECT_TRUE(bounds.inflated(Eigen::Vector3d::Constant(1e-6)).contains(v.cast<double>()));
    if (budget >= 200) {  // fine enough to keep the outline: the extent within 10 %
      const core::Aabb b = meshBounds(coarse);
      EXPECT_LT((b.size() - bounds.size()).cwiseAbs().maxCoeff(), 0.1 * bounds.size().maxCoeff()) << budget;
    }
  }
  const core::TriangleMesh same = clusteredMesh(sphere, sphere.triangles.size());
  EXPECT_EQ(same.vertices, sphere.vertices);
  EXPECT_EQ(same.triangles, sphere.triangles);
  // A mesh of one repeated point has no size and still ends.
  core::TriangleMesh point;
  point.vertices.assign(3, Eigen::Vector3f(1, 2, 3));
  point.triangles.assign(5, Eigen::Vector3i(0, 1, 2));
  EXPECT_TRUE(clusteredMesh(point, 2).triangles.empty());
}

TEST(SceneMeshOps, BoundsAndTheWorldBoxMeshAreTheBoxes) {
  EXPECT_EQ(meshBounds({}).min_m.x(), kInf);
  sim::OrientedBox box;
  box.size_m = {0.4, 0.2, 0.1};
  box.T_W_B = Eigen::Translation3d(1.0, -2.0, 0.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const core::TriangleMesh m = worldBoxMesh(box);
  EXPECT_EQ(m.triangles.size(), 12u);
  std::vector<Eigen::Vector3d> corners;
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0})
      for (const double sz : {-1.0, 1.0}) corners.push_back(box.T_W_B * Eigen::Vector3d(0.2 * sx, 0.1 * sy, 0.05 * sz));
  for (const Eigen::Vector3f& v : m.vertices) {
    const double nearest = std::min_element(corners.begin(), corners.end(), [&](const auto& a, const auto& b) {
                             return (a - v.cast<double>()).norm() < (b - v.cast<double>()).norm();
                           })->operator-(v.cast<double>()).norm();
    EXPECT_LT(nearest, 1e-6);
  }
  const core::Aabb b = bounded(m).bounds_W;
  core::Aabb want{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
  for (const auto& c : corners) want.extend(c);
  EXPECT_LT((b.min_m - want.min_m).norm(), 1e-6);
  EXPECT_LT((b.max_m - want.max_m).norm(), 1e-6);
}

}  // namespace
}  // namespace apm::app
