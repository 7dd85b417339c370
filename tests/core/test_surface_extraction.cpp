#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "analytic_depth.hpp"
#include "apm/core/surface_extraction.hpp"

namespace apm::core {
namespace {

const Eigen::Vector3d kOrigin(-0.15, -0.15, 0.0);
const Eigen::Vector3d kCentre(0.0, 0.0, 0.15);
constexpr double kRadius = 0.08;

TsdfVolume sphereVolume(int views) {
  test::AnalyticScene scene;
  scene.spheres.push_back({kCentre, kRadius});
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int n = 0; n < views; ++n) {
    const double z = 1.0 - 2.0 * (n + 0.5) / views, rxy = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d dir(rxy * std::cos(golden * n), rxy * std::sin(golden * n), z);
    const auto T = test::lookAt(kCentre + 0.7 * dir, kCentre);
    vol.integrate(scene.render(in, T), in, T);
  }
  return vol;
}

TEST(SurfaceExtraction, SphereMeshIsWatertightOrientedAndOnTheSurface) {
  const TsdfVolume vol = sphereVolume(20);
  const TriangleMesh mesh = extractSurfaceMesh(vol);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  // Closed: every directed edge is matched by as many reverse uses (two triangles per edge,
  // or four at the rare saddle faces where surface nets is non-manifold).
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  std::size_t non_manifold = 0;
  for (const auto& [edge, count] : directed) {
    const auto it = directed.find({edge.second, edge.first});
    ASSERT_NE(it, directed.end()) << "open edge " << edge.first << "-" << edge.second;
    EXPECT_EQ(it->second, count);
    if (count > 1) ++non_manifold;
  }
  EXPECT_LT(non_manifold, directed.size() / 200);
  const double half_voxel = 0.5 * vol.voxelSize_m();
  for (const auto& v : mesh.vertices)
    EXPECT_LT(std::abs((v.cast<double>() - kCentre).norm() - kRadius), half_voxel);
  // Outward orientation: the enclosed volume is positive and close to the sphere's.
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>() - kCentre;
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>() - kCentre;
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>() - kCentre;
    volume += a.dot(b.cross(c)) / 6.0;
  }
  const double exact = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;
  EXPECT_NEAR(volume, exact, 0.05 * exact);
}

TEST(SurfaceExtraction, PartialViewGivesOpenMeshOnlyOverObservedVoxels) {
  const TsdfVolume vol = sphereVolume(1);
  const TriangleMesh mesh = extractSurfaceMesh(vol);
  ASSERT_GT(mesh.triangles.size(), 100u);
  // Every vertex lies in a cell whose 8 voxels are observed.
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d g = vol.worldToGrid(v.cast<double>());
    const Eigen::Vector3i c(int(std::floor(g.x())), int(std::floor(g.y())), int(std::floor(g.z())));
    for (int n = 0; n < 8; ++n) EXPECT_TRUE(vol.observed(c.x() + (n >> 2), c.y() + ((n >> 1) & 1), c.z() + (n & 1)));
  }
  std::map<std::pair<int, int>, int> undirected;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++undirected[std::minmax(t[e], t[(e + 1) % 3])];
  int border = 0;
  for (const auto& [edge, count] : undirected) {
    EXPECT_LE(count, 2);
    if (count == 1) ++border;
  }
  EXPECT_GT(border, 0);  // one view sees only a cap: the mesh is open
}

TEST(SurfaceExtraction, EmptyVolumeGivesNothing) {
  const TsdfVolume vol({}, kOrigin);
  EXPECT_TRUE(extractSurfaceMesh(vol).empty());
  EXPECT_TRUE(extractSurfacePoints(vol).empty());
}

TEST(SurfaceExtraction, PointNormalsAreUnitAndOutward) {
  const TsdfVolume vol = sphereVolume(12);
  const PointCloud cloud = extractSurfacePoints(vol);
  ASSERT_TRUE(cloud.hasNormals());
  for (std::size_t n = 0; n < cloud.points.size(); ++n) {
    EXPECT_NEAR(cloud.normals[n].norm(), 1.0f, 1e-4f);
    const Eigen::Vector3d radial = (cloud.points[n].cast<double>() - kCentre).normalized();
    EXPECT_GT(cloud.normals[n].cast<double>().dot(radial), 0.8);
  }
}

}  // namespace
}  // namespace apm::core
