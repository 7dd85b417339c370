#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_depth.hpp"
#include "apm/core/surface_extraction.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {
namespace {

using test::AnalyticScene;
using test::lookAt;

// Slow, obviously correct transcription of Open3D 0.16 UniformTSDFVolume::Integrate, in double,
// no incremental stepping. Also flags voxels whose outcome hinges on rounding: the projected
// coordinate lies within kAmbiguousPx of a pixel boundary or image border, or the sdf within
// kAmbiguousSdf of -truncation (float and double may then legitimately pick differently).
constexpr double kAmbiguousPx = 5e-4;
constexpr double kAmbiguousSdf = 1e-5;
// Fast (float) vs reference (double) tsdf agreement on unambiguous voxels.
constexpr double kTsdfTolerance = 2e-5;

struct ReferenceVolume {
  int res;
  double voxel, trunc;
  Eigen::Vector3d origin;
  std::vector<double> tsdf, weight;
  std::vector<char> ambiguous;

  ReferenceVolume(const TsdfVolume::Config& c, const Eigen::Vector3d& o)
      : res(c.resolution), voxel(c.voxelSize_m()), trunc(c.truncation_m), origin(o) {
    const auto n = static_cast<std::size_t>(res * res * res);
    tsdf.assign(n, 0.0);
    weight.assign(n, 0.0);
    ambiguous.assign(n, 0);
  }

  void integrate(const DepthImage& depth, const CameraIntrinsics& in, const Eigen::Isometry3d& T_W_C) {
    const Eigen::Isometry3d T_C_W = T_W_C.inverse();
    for (int i = 0; i < res; ++i)
      for (int j = 0; j < res; ++j)
        for (int k = 0; k < res; ++k) {
          const std::size_t n = static_cast<std::size_t>((i * res + j) * res + k);
          const Eigen::Vector3d p = T_C_W * (origin + voxel * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
          if (p.z() <= 0.0) continue;
          const double uf = p.x() * in.fx_px / p.z() + in.cx_px + 0.5;
          const double vf = p.y() * in.fy_px / p.z() + in.cy_px + 0.5;
          const auto near_edge = [](double x) { return std::abs(x - std::round(x)) < kAmbiguousPx; };
          const bool amb_px = near_edge(uf) || near_edge(vf);
          if (!(uf >= 0.0001 && uf < in.width_px - 0.0001 && vf >= 0.0001 && vf < in.height_px - 0.0001)) {
            if (amb_px) ambiguous[n] = 1;
            continue;
          }
          const int u = static_cast<int>(uf), v = static_cast<int>(vf);
          const double d = depth.at(u, v);
          if (amb_px) ambiguous[n] = 1;
          if (d <= 0.0) continue;
          const double a = (u - in.cx_px) / in.fx_px, b = (v - in.cy_px) / in.fy_px;
          const double sdf = (d - p.z()) * std::sqrt(1.0 + a * a + b * b);
          if (std::abs(sdf + trunc) < kAmbiguousSdf) ambiguous[n] = 1;
          if (sdf > -trunc) {
            const double t = std::min(1.0, sdf / trunc);
            tsdf[n] = (tsdf[n] * weight[n] + t) / (weight[n] + 1.0);
            weight[n] += 1.0;
          }
        }
  }
};

// Cameras on a sphere around `target` (Fibonacci directions).
std::vector<Eigen::Isometry3d> viewsAround(const Eigen::Vector3d& target, double radius, int count) {
  std::vector<Eigen::Isometry3d> views;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int n = 0; n < count; ++n) {
    const double z = 1.0 - 2.0 * (n + 0.5) / count;
    const double rxy = std::sqrt(1.0 - z * z);
    const double phi = golden * n;
    const Eigen::Vector3d dir(rxy * std::cos(phi), rxy * std::sin(phi), z);
    views.push_back(lookAt(target + radius * dir, target));
  }
  return views;
}

const Eigen::Vector3d kOrigin(-0.15, -0.15, 0.0);
const Eigen::Vector3d kCentre(0.0, 0.0, 0.15);
constexpr double kRadius = 0.08;

TEST(TsdfVolume, ConfigDefaultsMatchReference) {
  const TsdfVolume::Config c;
  EXPECT_DOUBLE_EQ(c.size_m, 0.3);
  EXPECT_EQ(c.resolution, 40);
  EXPECT_DOUBLE_EQ(c.truncation_m, 0.03);
  EXPECT_DOUBLE_EQ(c.voxelSize_m(), 0.0075);
  EXPECT_TRUE(c.validate().empty());
  TsdfVolume::Config bad;
  bad.resolution = 0;
  EXPECT_NE(bad.validate().find("resolution"), std::string::npos);
  EXPECT_THROW(TsdfVolume{bad}, std::invalid_argument);
}

TEST(TsdfVolume, OriginForTarget) {
  const Eigen::Vector3d o = TsdfVolume::originForTarget({1.0, 2.0, 0.8}, 0.75);
  EXPECT_NEAR(o.x(), 0.85, 1e-12);
  EXPECT_NEAR(o.y(), 1.85, 1e-12);
  EXPECT_NEAR(o.z(), 0.76, 1e-12);
}

TEST(TsdfVolume, WorldVoxelHelpers) {
  TsdfVolume vol({}, kOrigin);
  const Eigen::Vector3d c = vol.voxelCentre_W(3, 4, 5);
  EXPECT_EQ(vol.worldToVoxel(c), Eigen::Vector3i(3, 4, 5));
  EXPECT_TRUE(vol.worldToGrid(c).isApprox(Eigen::Vector3d(3, 4, 5)));
  EXPECT_TRUE(vol.containsWorld(c));
  EXPECT_FALSE(vol.containsWorld(kOrigin - Eigen::Vector3d::Constant(1e-6)));
  EXPECT_EQ(vol.index(1, 2, 3), static_cast<std::size_t>((1 * 40 + 2) * 40 + 3));
  EXPECT_EQ(vol.tsdfOrUnobserved(0, 0, 0), -1.0f);
  EXPECT_EQ(vol.tsdfOrUnobserved(-1, 0, 0), -1.0f);
  EXPECT_DOUBLE_EQ(vol.sampleTsdf(Eigen::Vector3d(5, 5, 5)), -1.0);
}

TEST(TsdfVolume, RejectsMismatchedDepth) {
  TsdfVolume vol({}, kOrigin);
  DepthImage small(10, 10);
  EXPECT_THROW(vol.integrate(small, CameraIntrinsics{}, Eigen::Isometry3d::Identity()),
               std::invalid_argument);
}

TEST(TsdfVolume, SphereZeroCrossingsNearSurfaceAndInteriorUnobserved) {
  AnalyticScene scene;
  scene.spheres.push_back({kCentre, kRadius});
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  for (const auto& T : viewsAround(kCentre, 0.7, 14)) vol.integrate(scene.render(in, T), in, T);
  const double voxel = vol.voxelSize_m();
  const PointCloud pts = extractSurfacePoints(vol);
  ASSERT_GT(pts.points.size(), 500u);
  double worst = 0.0;
  for (std::size_t n = 0; n < pts.points.size(); ++n) {
    const Eigen::Vector3d p = pts.points[n].cast<double>();
    worst = std::max(worst, std::abs((p - kCentre).norm() - kRadius));
    // Normals point outward (to free space).
    EXPECT_GT(pts.normals[n].cast<double>().dot((p - kCentre).normalized()), 0.8);
  }
  EXPECT_LT(worst, voxel) << "zero crossing farther than one voxel from the sphere";
  // Interior deeper than the truncation band (plus half a voxel diagonal) is never integrated.
  int deep = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k)
        if ((vol.voxelCentre_W(i, j, k) - kCentre).norm() < kRadius - 0.03 - 1e-3) {
          ++deep;
          EXPECT_FALSE(vol.observed(i, j, k)) << i << "," << j << "," << k;
        }
  EXPECT_GT(deep, 50);
}

TEST(TsdfVolume, BoxZeroCrossingsNearSurface) {
  AnalyticScene scene;
  const Aabb box{{-0.06, -0.04, 0.05}, {0.06, 0.04, 0.17}};
  scene.boxes.push_back(box);
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  for (const auto& T : viewsAround(box.center(), 0.7, 14)) vol.integrate(scene.render(in, T), in, T);
  const PointCloud pts = extractSurfacePoints(vol);
  ASSERT_GT(pts.points.size(), 500u);
  // Projective TSDF (Open3D's semantics) is biased near box edges: a view that sees face A
  // writes negative values just outside the hidden neighbouring face B. Away from the edges
  // (more than one truncation band from the two other slabs) the crossing is within one voxel.
  const double trunc = vol.truncation_m();
  double worst_face = 0.0, worst_all = 0.0;
  std::size_t face_points = 0;
  for (const auto& pf : pts.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double e = std::abs(test::boxSignedDistance(box, p));
    worst_all = std::max(worst_all, e);
    int inside_slabs = 0;
    for (int a = 0; a < 3; ++a)
      if (p[a] > box.min_m[a] + trunc && p[a] < box.max_m[a] - trunc) ++inside_slabs;
    if (inside_slabs >= 2) {
      ++face_points;
      worst_face = std::max(worst_face, e);
    }
  }
  EXPECT_GT(face_points, 100u);
  EXPECT_LT(worst_face, vol.voxelSize_m());
  EXPECT_LT(worst_all, 3.0 * vol.voxelSize_m());
}

TEST(TsdfVolume, WeightsCountViewsAndFreeSpaceIsOne) {
  AnalyticScene scene;
  scene.spheres.push_back({kCentre, kRadius});
  scene.floor = true;
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  const int views = 5;
  for (int n = 0; n < views; ++n) {
    const double a = 2.0 * std::numbers::pi * n / views;
    const auto T = lookAt(kCentre + Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 0.45), kCentre);
    vol.integrate(scene.render(in, T), in, T);
  }
  // The top corners are far from every surface and inside every frustum.
  for (const auto& ijk : {Eigen::Vector3i(0, 0, 39), Eigen::Vector3i(39, 39, 39), Eigen::Vector3i(0, 39, 39)}) {
    EXPECT_EQ(vol.weight(ijk.x(), ijk.y(), ijk.z()), float(views));
    EXPECT_EQ(vol.tsdf(ijk.x(), ijk.y(), ijk.z()), 1.0f);
  }
  // Just above the sphere top: observed by every view, positive, below 1.
  const Eigen::Vector3i top = vol.worldToVoxel(kCentre + Eigen::Vector3d(0, 0, kRadius + 0.006));
  EXPECT_EQ(vol.weight(top.x(), top.y(), top.z()), float(views));
  EXPECT_GT(vol.tsdf(top.x(), top.y(), top.z()), 0.0f);
  EXPECT_LT(vol.tsdf(top.x(), top.y(), top.z()), 1.0f);
  // Integrating the same image again adds one to each observed weight.
  const auto T = lookAt(kCentre + Eigen::Vector3d(0.8, 0, 0.45), kCentre);
  const TsdfVolume before = vol;
  vol.integrate(scene.render(in, T), in, T);
  EXPECT_EQ(vol.weight(0, 0, 39), float(views + 1));
  vol.reset();
  EXPECT_EQ(vol.observedCount(), 0u);
  EXPECT_GT(before.observedCount(), 0u);
}

TEST(TsdfVolume, OutsideFrustumStaysUnobserved) {
  AnalyticScene scene;
  scene.floor = true;
  scene.spheres.push_back({kCentre, kRadius});
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  // Close camera looking at one corner: most of the cube is outside the image.
  const auto T = lookAt(Eigen::Vector3d(0.35, 0.35, 0.45), Eigen::Vector3d(0.12, 0.12, 0.1));
  vol.integrate(scene.render(in, T), in, T);
  const Eigen::Isometry3d T_C_W = T.inverse();
  int outside = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector3d p = T_C_W * vol.voxelCentre_W(i, j, k);
        const double u = p.x() * in.fx_px / p.z() + in.cx_px + 0.5;
        const double v = p.y() * in.fy_px / p.z() + in.cy_px + 0.5;
        if (p.z() <= 0 || u < -0.01 || v < -0.01 || u > in.width_px + 0.01 || v > in.height_px + 0.01) {
          ++outside;
          EXPECT_FALSE(vol.observed(i, j, k));
        }
      }
  EXPECT_GT(outside, 5000);
  EXPECT_GT(vol.observedCount(), 1000u);
}

TEST(TsdfVolume, LookingAwayObservesNothing) {
  AnalyticScene scene;
  scene.floor = true;
  TsdfVolume vol({}, kOrigin);
  const auto in = test::intrinsics320();
  const auto T = lookAt(Eigen::Vector3d(1.0, 0, 0.5), Eigen::Vector3d(3.0, 0, 0.0));
  vol.integrate(scene.render(in, T), in, T);
  EXPECT_EQ(vol.observedCount(), 0u);
}

void compareWithReference(const CameraIntrinsics& in, int num_threads) {
  AnalyticScene scene;
  scene.floor = true;
  scene.spheres.push_back({kCentre, kRadius});
  scene.boxes.push_back({{0.02, -0.12, 0.0}, {0.1, -0.05, 0.2}});
  TsdfVolume::Config cfg;
  cfg.num_threads = num_threads;
  TsdfVolume fast(cfg, kOrigin);
  ReferenceVolume ref(cfg, kOrigin);
  std::vector<Eigen::Isometry3d> poses = {
      lookAt({1.9, 0.3, 1.1}, kCentre),              // the reference viewing distance
      lookAt({-0.6, 0.5, 0.7}, kCentre),
      lookAt({0.2, -0.7, 0.3}, {0.0, 0.0, 0.2}),
      lookAt({0.3, 0.3, 0.35}, {0.1, 0.1, 0.1}),      // close: the cube leaves the frustum
      lookAt({0.0, 0.05, 0.16}, {0.5, 0.3, 0.1}),     // camera inside the cube
      lookAt({0.02, 0.01, 1.2}, kCentre),            // top-down
  };
  for (const auto& T : poses) {
    const DepthImage d = scene.render(in, T);
    fast.integrate(d, in, T);
    ref.integrate(d, in, T);
  }
  std::size_t ambiguous = 0, compared = 0;
  double worst = 0.0;
  for (std::size_t n = 0; n < ref.tsdf.size(); ++n) {
    if (ref.ambiguous[n]) {
      ++ambiguous;
      continue;
    }
    ++compared;
    ASSERT_EQ(fast.weightData()[n], ref.weight[n]) << "voxel " << n;
    worst = std::max(worst, std::abs(fast.tsdfData()[n] - ref.tsdf[n]));
  }
  EXPECT_LT(worst, kTsdfTolerance);
  EXPECT_LT(ambiguous, ref.tsdf.size() / 40) << "too many rounding-ambiguous voxels";
  EXPECT_GT(fast.observedCount(), 20000u);
  std::cout << "  " << in.width_px << "x" << in.height_px << " threads " << num_threads
            << ": compared " << compared << ", ambiguous " << ambiguous << ", max |diff| " << worst
            << "\n";
}

TEST(TsdfVolume, MatchesSlowReferenceIntegrator320) { compareWithReference(test::intrinsics320(), 1); }
TEST(TsdfVolume, MatchesSlowReferenceIntegrator640) { compareWithReference(test::intrinsics640(), 1); }
TEST(TsdfVolume, MatchesSlowReferenceIntegratorThreaded) { compareWithReference(test::intrinsics320(), 3); }

TEST(TsdfVolume, SetDataValidates) {
  TsdfVolume vol({}, kOrigin);
  EXPECT_THROW(vol.setData({1.0f}, {1.0f}), std::invalid_argument);
  std::vector<float> t(vol.voxelCount(), 0.5f), w(vol.voxelCount(), 1.0f);
  t[7] = 2.0f;
  EXPECT_THROW(vol.setData(t, w), std::invalid_argument);
  t[7] = 0.25f;
  vol.setData(t, w);
  EXPECT_EQ(vol.tsdfData()[7], 0.25f);
  EXPECT_EQ(vol.observedCount(), vol.voxelCount());
}

}  // namespace
}  // namespace apm::core
