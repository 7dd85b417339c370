// The TSDF of frames rendered by the simulator's OSMesa camera: the zero crossing lies within
// one voxel of the true surface, and what no camera saw stays unobserved.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "apm/core/look_at.hpp"
#include "apm/core/surface_extraction.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm {
namespace {

const Eigen::Vector3d kCentre_W(1.0, 0.5, 0.9);

// Views on a ring around the centre, from above (elevation in radians).
std::vector<Eigen::Isometry3d> ringViews(int count, double distance_m, double elevation_rad) {
  std::vector<Eigen::Isometry3d> views;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * std::numbers::pi * i / count + 0.3;
    const Eigen::Vector3d eye =
        kCentre_W + distance_m * Eigen::Vector3d(std::cos(elevation_rad) * std::cos(a),
                                                 std::cos(elevation_rad) * std::sin(a),
                                                 std::sin(elevation_rad));
    views.push_back(core::lookAtCameraPose(eye, kCentre_W));
  }
  return views;
}

core::TsdfVolume integrateRendered(const core::TriangleMesh& mesh_W,
                                   const std::vector<Eigen::Isometry3d>& views) {
  const core::CameraConfig camera;  // reference 320x240 head camera
  sim::DepthRenderer renderer(camera);
  renderer.setScene(mesh_W);
  core::TsdfVolume tsdf(core::TsdfVolume::Config{},
                        kCentre_W - Eigen::Vector3d::Constant(0.15));
  for (const auto& T_W_C : views) tsdf.integrate(renderer.render(T_W_C), camera.intrinsics, T_W_C);
  return tsdf;
}

// Every zero crossing (kept by `select`) within tolerance of the surface given by an exact
// distance function.
void expectSurfaceWithin(const core::PointCloud& points, double tolerance_m,
                         const std::function<double(const Eigen::Vector3d&)>& distance,
                         std::size_t min_points) {
  ASSERT_GE(points.points.size(), min_points);
  double worst = 0.0;
  for (const auto& p : points.points) worst = std::max(worst, std::abs(distance(p.cast<double>())));
  EXPECT_LT(worst, tolerance_m) << "worst zero-crossing error " << worst << " m";
}

TEST(TsdfOfRenderedFrames, SphereZeroCrossingWithinOneVoxel) {
  const double radius = 0.08;
  core::TriangleMesh sphere = sim::makeSphereMesh(radius, 256);
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  T_W_O.translation() = kCentre_W;
  const auto tsdf = integrateRendered(sphere.transformed(T_W_O), ringViews(4, 0.8, 0.5));
  expectSurfaceWithin(
      core::extractSurfacePoints(tsdf), tsdf.voxelSize_m(),
      [&](const Eigen::Vector3d& p) { return (p - kCentre_W).norm() - radius; }, 500);
  // The sphere's centre lies 8 cm behind every visible surface: never observed.
  const Eigen::Vector3i c = tsdf.worldToVoxel(kCentre_W);
  EXPECT_FALSE(tsdf.observed(c.x(), c.y(), c.z()));
  // Below the sphere (all views look down from 29 deg) stays unobserved too.
  const Eigen::Vector3i below = tsdf.worldToVoxel(kCentre_W - Eigen::Vector3d(0, 0, radius + 0.01));
  EXPECT_FALSE(tsdf.observed(below.x(), below.y(), below.z()));
}

TEST(TsdfOfRenderedFrames, BoxZeroCrossingWithinOneVoxel) {
  const Eigen::Vector3d half(0.10, 0.075, 0.09);  // faces large against the truncation
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  T_W_O.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_O.translation() = kCentre_W;
  const core::TriangleMesh box = sim::makeBoxMesh(2.0 * half).transformed(T_W_O);
  const auto tsdf = integrateRendered(box, ringViews(5, 1.0, 0.6));
  // Exact signed distance to a box, and distance to its nearest edge, in the box frame.
  const Eigen::Isometry3d T_O_W = T_W_O.inverse();
  const auto box_distance = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d q = (T_O_W * p_W).cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  const auto edge_distance = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d q = (T_O_W * p_W).cwiseAbs() - half;
    double d = 1e9;
    for (int a = 0; a < 3; ++a) d = std::min(d, std::hypot(q((a + 1) % 3), q((a + 2) % 3)));
    return d;
  };
  // A projective TSDF (Open3D's, which we reproduce) rounds convex edges: voxels just inside an
  // edge project onto pixels that see the farther face and read positive. So faces are held to
  // one voxel and the band within the truncation distance of an edge to that distance.
  const core::PointCloud points = core::extractSurfacePoints(tsdf);
  core::PointCloud faces, edges;
  for (const auto& p : points.points)
    (edge_distance(p.cast<double>()) > tsdf.truncation_m() ? faces : edges).points.push_back(p);
  expectSurfaceWithin(faces, tsdf.voxelSize_m(), box_distance, 300);
  expectSurfaceWithin(edges, tsdf.truncation_m(), box_distance, 50);
  const Eigen::Vector3i c = tsdf.worldToVoxel(kCentre_W);
  EXPECT_FALSE(tsdf.observed(c.x(), c.y(), c.z()));
}

TEST(TsdfOfRenderedFrames, UnseenRegionStaysUnobserved) {
  // One view from the +x side: voxels on the far (-x) side, beyond the truncation behind the
  // sphere, are in its shadow.
  const double radius = 0.08;
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  T_W_O.translation() = kCentre_W;
  const auto tsdf = integrateRendered(sim::makeSphereMesh(radius, 128).transformed(T_W_O),
                                      {core::lookAtCameraPose(kCentre_W + Eigen::Vector3d(0.8, 0, 0),
                                                              kCentre_W)});
  std::size_t shadow_observed = 0, shadow_total = 0;
  for (int i = 0; i < tsdf.resolution(); ++i)
    for (int j = 0; j < tsdf.resolution(); ++j)
      for (int k = 0; k < tsdf.resolution(); ++k) {
        const Eigen::Vector3d p = tsdf.voxelCentre_W(i, j, k);
        const Eigen::Vector2d yz(p.y() - kCentre_W.y(), p.z() - kCentre_W.z());
        // Inside the sphere's shadow cylinder (shrunk by a voxel for the perspective fan-out)
        // and more than truncation + a voxel behind the front surface.
        if (yz.norm() < radius - 0.02 && p.x() < kCentre_W.x() - 0.01) {
          ++shadow_total;
          if (tsdf.observed(i, j, k)) ++shadow_observed;
        }
      }
  ASSERT_GT(shadow_total, 1000u);
  EXPECT_EQ(shadow_observed, 0u);
  // ... while the free space just in front of the visible cap was seen.
  const Eigen::Vector3i front = tsdf.worldToVoxel(kCentre_W + Eigen::Vector3d(radius + 0.012, 0, 0));
  ASSERT_TRUE(tsdf.observed(front.x(), front.y(), front.z()));
  EXPECT_GT(tsdf.tsdf(front.x(), front.y(), front.z()), 0.0f);
}

}  // namespace
}  // namespace apm
