#include <gtest/gtest.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "apm/core/look_at.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

using core::CameraConfig;
using core::DepthImage;
using core::TriangleMesh;
constexpr double kInf = std::numeric_limits<double>::infinity();


// Analytic shapes in the world frame. intersect() returns the ray parameter of the first hit
// with t > 0 (inf if none) for the ray o + t d.
struct Shape {
  virtual ~Shape() = default;
  [[nodiscard]] virtual double intersect(const Eigen::Vector3d& o,
                                         const Eigen::Vector3d& d) const = 0;
};

// Square of side `side` centred on T's origin in T's local z = 0 plane.
struct Square : Shape {
  Eigen::Isometry3d T;
  double side;
  Square(const Eigen::Isometry3d& pose, double s) : T(pose), side(s) {}
  [[nodiscard]] double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    const Eigen::Vector3d ol = T.inverse() * o;
    const Eigen::Vector3d dl = T.linear().transpose() * d;
    if (std::abs(dl.z()) < 1e-15) return kInf;
    const double t = -ol.z() / dl.z();
    if (t <= 0.0) return kInf;
    const Eigen::Vector3d p = ol + t * dl;
    if (std::abs(p.x()) > side / 2 || std::abs(p.y()) > side / 2) return kInf;
    return t;
  }
};

struct Box : Shape {
  Eigen::Isometry3d T;
  Eigen::Vector3d half;
  Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) : T(pose), half(size / 2) {}
  [[nodiscard]] double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    const Eigen::Vector3d ol = T.inverse() * o;
    const Eigen::Vector3d dl = T.linear().transpose() * d;
    double t0 = -kInf;
    double t1 = kInf;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(dl[i]) < 1e-15) {
        if (std::abs(ol[i]) > half[i]) return kInf;
        continue;
      }
      double a = (-half[i] - ol[i]) / dl[i];
      double b = (half[i] - ol[i]) / dl[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1) return kInf;
    if (t0 > 0.0) return t0;
    return t1 > 0.0 ? t1 : kInf;  // camera inside the box: the far wall
  }
};

struct Sphere : Shape {
  Eigen::Vector3d c;
  double r;
  Sphere(const Eigen::Vector3d& centre, double radius) : c(centre), r(radius) {}
  [[nodiscard]] double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const override {
    const Eigen::Vector3d oc = o - c;
    const double a = d.squaredNorm();
    const double b = oc.dot(d);
    const double cc = oc.squaredNorm() - r * r;
    const double disc = b * b - a * cc;
    if (disc < 0.0) return kInf;
    const double s = std::sqrt(disc);
    const double t0 = (-b - s) / a;
    const double t1 = (-b + s) / a;
    if (t0 > 0.0) return t0;
    return t1 > 0.0 ? t1 : kInf;
  }
};

struct Scene {
  TriangleMesh mesh;
  std::vector<std::shared_ptr<Shape>> shapes;
  void add(const TriangleMesh& m, std::shared_ptr<Shape> s) {
    mesh.append(m);
    shapes.push_back(std::move(s));
  }
};

// Per-pixel analytic depth (optical z) and a label: shape index, -1 nothing, -2 out of range.
struct Expected {
  std::vector<double> depth;
  std::vector<int> label;
};

Expected expectedDepth(const Scene& scene, const CameraConfig& cam, const Eigen::Isometry3d& T_W_C) {
  const auto& k = cam.intrinsics;
  Expected e;
  const auto n = static_cast<std::size_t>(k.width_px * k.height_px);
  e.depth.assign(n, 0.0);
  e.label.assign(n, -1);
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      // Ray with optical z = 1, so the ray parameter is the optical z of the hit.
      const Eigen::Vector3d d = T_W_C.linear() * k.pixelRay(u, v);
      double best = kInf;
      int label = -1;
      for (std::size_t s = 0; s < scene.shapes.size(); ++s) {
        const double t = scene.shapes[s]->intersect(T_W_C.translation(), d);
        // Geometry nearer than near_m is clipped away: what lies behind it shows.
        if (t >= cam.near_m && t < best) {
          best = t;
          label = static_cast<int>(s);
        }
      }
      const auto i = static_cast<std::size_t>(v * k.width_px + u);
      if (label >= 0 && best > cam.far_m) label = -2;
      e.label[i] = label;
      e.depth[i] = label >= 0 ? best : 0.0;
    }
  }
  return e;
}

struct Comparison {
  int compared = 0;     // interior hit pixels compared
  int background = 0;   // interior no-hit pixels
  double max_err_m = 0.0;
  int bad_depth = 0;    // |error| >= tol
  int bad_background = 0;
};

// Compares on pixels whose 3x3 neighbourhood has one label (away from silhouettes and from the
// far-plane boundary).
Comparison compare(const DepthImage& img, const Expected& e, const CameraConfig& cam,
                   double tol_m = 1e-3) {
  const int w = cam.intrinsics.width_px;
  const int h = cam.intrinsics.height_px;
  Comparison c;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int label = e.label[static_cast<std::size_t>(v * w + u)];
      bool interior = true;
      for (int dv = -1; dv <= 1 && interior; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int uu = std::clamp(u + du, 0, w - 1);
          const int vv = std::clamp(v + dv, 0, h - 1);
          if (e.label[static_cast<std::size_t>(vv * w + uu)] != label) {
            interior = false;
            break;
          }
        }
      }
      if (!interior) continue;
      const double got = img.at(u, v);
      if (label < 0) {
        ++c.background;
        if (got != 0.0) ++c.bad_background;
        continue;
      }
      const double want = e.depth[static_cast<std::size_t>(v * w + u)];
      if (want > cam.far_m - 1e-3 || want < cam.near_m + 1e-3) continue;  // ambiguous at a clip plane
      ++c.compared;
      const double err = std::abs(got - want);
      c.max_err_m = std::max(c.max_err_m, err);
      if (!(err < tol_m)) ++c.bad_depth;
    }
  }
  return c;
}

void expectMatches(const Comparison& c, int min_compared) {
  EXPECT_GE(c.compared, min_compared);
  EXPECT_EQ(c.bad_depth, 0) << "max error " << c.max_err_m * 1e3 << " mm";
  EXPECT_EQ(c.bad_background, 0);
  std::printf("      compared %d px (max |err| %.4f mm), %d background px\n", c.compared,
              c.max_err_m * 1e3, c.background);
}

CameraConfig referenceCamera() { return CameraConfig{}; }  // 320x240, fx = fy = 230.5

Scene floorScene() {
  Scene s;
  s.add(makePlaneMesh(20.0), std::make_shared<Square>(Eigen::Isometry3d::Identity(), 20.0));
  return s;
}

Scene boxOnFloorScene(bool with_floor = true) {
  Scene s;
  if (with_floor) s = floorScene();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(2.0, 0.3, 0.25));
  T.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  T.rotate(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d size(0.4, 0.3, 0.5);
  s.add(makeBoxMesh(size).transformed(T), std::make_shared<Box>(T, size));
  return s;
}

const Eigen::Isometry3d kObliquePose =
    core::lookAtCameraPose(Eigen::Vector3d(0.2, -0.4, 1.3), Eigen::Vector3d(2.0, 0.3, 0.2));

TEST(DepthRenderer, ObliqueFloorMatchesAnalyticPlane) {
  const CameraConfig cam = referenceCamera();
  const Scene scene = floorScene();
  // Tilted about two axes so that rows and columns both see a depth gradient.
  Eigen::Isometry3d T = core::lookAtCameraPose(Eigen::Vector3d(0.0, 0.0, 1.2), Eigen::Vector3d(3.0, 0.8, 0.0));
  T.rotate(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()));  // roll about the optical axis
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(T);
  ASSERT_EQ(img.width_px, 320);
  ASSERT_EQ(img.height_px, 240);
  const Expected e = expectedDepth(scene, cam, T);
  const Comparison c = compare(img, e, cam);
  expectMatches(c, 20000);
  // The floor extends beyond far_m = 5 m: that part (and the sky) must read 0.
  int beyond_far = 0;
  for (std::size_t i = 0; i < e.label.size(); ++i) beyond_far += (e.label[i] == -2);
  EXPECT_GT(beyond_far, 1000);
  EXPECT_GT(c.background, 5000);
}

TEST(DepthRenderer, FrontoParallelWallReadsConstantDepth) {
  const CameraConfig cam = referenceCamera();
  // Wall x = 2 facing the camera (normal -x), camera at the origin looking along +x.
  Eigen::Isometry3d Tw = Eigen::Isometry3d::Identity();
  Tw.translate(Eigen::Vector3d(2.0, 0.0, 0.0));
  Tw.rotate(Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitY()));
  Scene scene;
  scene.add(makePlaneMesh(3.0).transformed(Tw), std::make_shared<Square>(Tw, 3.0));
  const Eigen::Isometry3d T = core::lookAtCameraPose(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(T);
  const Expected e = expectedDepth(scene, cam, T);
  expectMatches(compare(img, e, cam), 60000);
  EXPECT_NEAR(img.at(160, 120), 2.0, 2e-4);
  // The 3 m wall at 2 m fills the 320x240 view (half-widths 1.39 m x 1.04 m).
  for (const float z : img.depth_m) ASSERT_NEAR(z, 2.0, 5e-4);
}

TEST(DepthRenderer, BoxMatchesAnalyticSlabs) {
  const CameraConfig cam = referenceCamera();
  const Scene scene = boxOnFloorScene();
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(kObliquePose);
  const Expected e = expectedDepth(scene, cam, kObliquePose);
  int box_px = 0;
  for (const int l : e.label) box_px += (l == 1);
  EXPECT_GT(box_px, 2000);
  expectMatches(compare(img, e, cam), 30000);
}

TEST(DepthRenderer, BoxSilhouetteFollowsPixelCentres) {
  // Box alone: the rasterised coverage must equal "pixel centre ray hits the box" everywhere,
  // bar pixels whose centre lies within float rounding of an edge.
  const CameraConfig cam = referenceCamera();
  const Scene scene = boxOnFloorScene(/*with_floor=*/false);
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(kObliquePose);
  const Expected e = expectedDepth(scene, cam, kObliquePose);
  int mismatches = 0;
  for (std::size_t i = 0; i < e.label.size(); ++i)
    mismatches += ((e.label[i] >= 0) != (img.depth_m[i] > 0.0f));
  EXPECT_LE(mismatches, 3);
  std::printf("      coverage mismatches: %d px\n", mismatches);
}

TEST(DepthRenderer, SphereMatchesAnalyticSphere) {
  const CameraConfig cam = referenceCamera();
  Scene scene = floorScene();
  const Eigen::Vector3d c(1.8, 0.1, 0.45);
  const double radius = 0.3;
  // 256 segments: the mesh lies within 0.05 mm of the sphere.
  scene.add(makeSphereMesh(radius, 256).transformed(Eigen::Isometry3d(Eigen::Translation3d(c))),
            std::make_shared<Sphere>(c, radius));
  const Eigen::Isometry3d T = core::lookAtCameraPose(Eigen::Vector3d(0.0, -0.3, 1.1), c);
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(T);
  const Expected e = expectedDepth(scene, cam, T);
  int sphere_px = 0;
  for (const int l : e.label) sphere_px += (l == 1);
  EXPECT_GT(sphere_px, 3000);
  expectMatches(compare(img, e, cam), 30000);
}

TEST(DepthRenderer, CameraInsideRoomSeesWalls) {
  // Backface culling is off: the inside of a box (its faces point away from the camera) shows.
  const CameraConfig cam = referenceCamera();
  Eigen::Isometry3d Tb = Eigen::Isometry3d::Identity();
  Tb.translate(Eigen::Vector3d(0.5, 0.2, 1.0));
  const Eigen::Vector3d size(4.0, 3.0, 2.5);
  Scene scene;
  scene.add(makeBoxMesh(size).transformed(Tb), std::make_shared<Box>(Tb, size));
  const Eigen::Isometry3d T = core::lookAtCameraPose(Eigen::Vector3d(0, 0, 1.2), Eigen::Vector3d(1.0, 0.6, 0.7));
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(T);
  const Expected e = expectedDepth(scene, cam, T);
  expectMatches(compare(img, e, cam), 60000);
  for (const float z : img.depth_m) ASSERT_GT(z, 0.0f);
}

TEST(DepthRenderer, OffCentreIntrinsicsMatch) {
  CameraConfig cam;
  cam.intrinsics.fx_px = 300.0;
  cam.intrinsics.fy_px = 260.0;
  cam.intrinsics.cx_px = 101.3;
  cam.intrinsics.cy_px = 150.7;
  const Scene scene = boxOnFloorScene();
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(kObliquePose);
  const Expected e = expectedDepth(scene, cam, kObliquePose);
  expectMatches(compare(img, e, cam), 30000);
}

TEST(DepthRenderer, VgaCameraMatches) {
  CameraConfig cam;
  cam.intrinsics = {640, 480, 461.0, 461.0, 319.5, 239.5};
  const Scene scene = boxOnFloorScene();
  DepthRenderer r(cam);
  r.setScene(scene.mesh);
  const DepthImage img = r.render(kObliquePose);
  ASSERT_EQ(img.width_px, 640);
  ASSERT_EQ(img.height_px, 480);
  ASSERT_EQ(img.depth_m.size(), 640u * 480u);
  const Expected e = expectedDepth(scene, cam, kObliquePose);
  expectMatches(compare(img, e, cam), 120000);
}

Scene wallAt(double x, double side = 4.0) {
  Eigen::Isometry3d Tw = Eigen::Isometry3d::Identity();
  Tw.translate(Eigen::Vector3d(x, 0.0, 0.0));
  Tw.rotate(Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitY()));
  Scene s;
  s.add(makePlaneMesh(side).transformed(Tw), std::make_shared<Square>(Tw, side));
  return s;
}

const Eigen::Isometry3d kAlongX = core::lookAtCameraPose(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));

TEST(DepthRenderer, SurfacesOutsideClipRangeReadZero) {
  const CameraConfig cam = referenceCamera();  // near 0.05 m, far 5 m
  DepthRenderer r(cam);
  auto allZero = [](const DepthImage& img) {
    return std::all_of(img.depth_m.begin(), img.depth_m.end(), [](float z) { return z == 0.0f; });
  };
  r.setScene(wallAt(0.03).mesh);  // nearer than near_m
  EXPECT_TRUE(allZero(r.render(kAlongX)));
  r.setScene(wallAt(5.2, 20.0).mesh);  // beyond far_m
  EXPECT_TRUE(allZero(r.render(kAlongX)));
  r.setScene(TriangleMesh{});  // nothing at all
  EXPECT_TRUE(allZero(r.render(kAlongX)));

  // A too-near surface in front of a wall is clipped away: the wall shows through.
  Scene both = wallAt(0.03, 0.02);
  both.mesh.append(wallAt(1.5).mesh);
  r.setScene(both.mesh);
  const DepthImage img = r.render(kAlongX);
  for (const float z : img.depth_m) ASSERT_NEAR(z, 1.5, 5e-4);

  // Just inside the range still renders.
  r.setScene(wallAt(4.9, 20.0).mesh);
  EXPECT_NEAR(r.render(kAlongX).at(160, 120), 4.9, 1e-3);
  r.setScene(wallAt(0.06, 1.0).mesh);
  EXPECT_NEAR(r.render(kAlongX).at(160, 120), 0.06, 1e-5);
}

TEST(DepthRenderer, RenderIsRepeatableAndSceneReplaceable) {
  const CameraConfig cam = referenceCamera();
  DepthRenderer r(cam);
  r.setScene(boxOnFloorScene().mesh);
  const DepthImage a = r.render(kObliquePose);
  const DepthImage b = r.render(kObliquePose);
  EXPECT_EQ(std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)), 0);
  r.setScene(wallAt(2.0).mesh);
  EXPECT_NEAR(r.render(kAlongX).at(10, 10), 2.0, 5e-4);
}

TEST(DepthRenderer, TwoRenderersAlternateInOneThread) {
  CameraConfig cam_a = referenceCamera();
  CameraConfig cam_b;
  cam_b.intrinsics = {160, 100, 120.0, 120.0, 80.0, 50.0};
  cam_b.far_m = 3.0;
  DepthRenderer ra(cam_a);
  DepthRenderer rb(cam_b);
  ra.setScene(wallAt(1.0).mesh);
  rb.setScene(wallAt(2.5).mesh);
  const DepthImage a0 = ra.render(kAlongX);
  const DepthImage b0 = rb.render(kAlongX);
  for (int i = 0; i < 3; ++i) {
    const DepthImage a = ra.render(kAlongX);
    const DepthImage b = rb.render(kAlongX);
    ASSERT_EQ(a.width_px, 320);
    ASSERT_EQ(b.width_px, 160);
    ASSERT_EQ(b.height_px, 100);
    EXPECT_EQ(a.depth_m, a0.depth_m);
    EXPECT_EQ(b.depth_m, b0.depth_m);
    for (const float z : a.depth_m) ASSERT_NEAR(z, 1.0, 2e-4);
    for (const float z : b.depth_m) ASSERT_NEAR(z, 2.5, 1e-3);
  }
  // A renderer created (and destroyed) in between does not disturb the others.
  { DepthRenderer rc(cam_a); rc.setScene(wallAt(3.0).mesh); (void)rc.render(kAlongX); }
  EXPECT_EQ(ra.render(kAlongX).depth_m, a0.depth_m);
  // setScene on one renderer while the other is current.
  rb.setScene(wallAt(2.0).mesh);
  EXPECT_EQ(ra.render(kAlongX).depth_m, a0.depth_m);
  EXPECT_NEAR(rb.render(kAlongX).at(80, 50), 2.0, 1e-3);
}

// A context current in two threads at once hangs or crashes Mesa. A renderer made on one thread
// and used on another (the server opens an episode on its HTTP thread, a worker runs it) must
// therefore leave its context current nowhere between calls.
TEST(DepthRenderer, LeavesNoContextCurrentBetweenCalls) {
  DepthRenderer r(referenceCamera());
  EXPECT_EQ(OSMesaGetCurrentContext(), nullptr) << "after construction";
  r.setScene(wallAt(1.0).mesh);
  EXPECT_EQ(OSMesaGetCurrentContext(), nullptr) << "after setScene";
  (void)r.render(kAlongX);
  EXPECT_EQ(OSMesaGetCurrentContext(), nullptr) << "after render";
}

TEST(DepthRenderer, MadeOnOneThreadAndUsedOnAnotherWhileTheFirstMakesMore) {
  const CameraConfig cam = referenceCamera();
  std::unique_ptr<DepthRenderer> handed_over;
  for (int i = 0; i < 12; ++i) {
    auto made_here = std::make_unique<DepthRenderer>(cam);
    const double wall_m = 1.0 + 0.1 * i;
    made_here->setScene(wallAt(wall_m).mesh);
    // The previous one renders on a worker while this thread makes and renders the next.
    bool worker_ok = true;
    std::thread worker;
    if (handed_over)
      worker = std::thread([&, r = std::move(handed_over), expected_m = wall_m - 0.1]() mutable {
        for (int k = 0; k < 10; ++k)
          worker_ok = worker_ok && std::abs(r->render(kAlongX).at(160, 120) - expected_m) < 1e-3;
      });
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(made_here->render(kAlongX).at(160, 120), wall_m, 1e-3);
    if (worker.joinable()) worker.join();
    EXPECT_TRUE(worker_ok) << "round " << i;
    handed_over = std::move(made_here);
  }
}

TEST(DepthRenderer, InvalidConfigThrows) {
  CameraConfig c;
  c.intrinsics.width_px = 0;
  EXPECT_THROW(DepthRenderer{c}, std::invalid_argument);
  c = CameraConfig{};
  c.intrinsics.fy_px = -1.0;
  EXPECT_THROW(DepthRenderer{c}, std::invalid_argument);
  c = CameraConfig{};
  c.intrinsics.cx_px = std::nan("");
  EXPECT_THROW(DepthRenderer{c}, std::invalid_argument);
  c = CameraConfig{};
  c.near_m = 0.0;
  EXPECT_THROW(DepthRenderer{c}, std::invalid_argument);
  c = CameraConfig{};
  c.far_m = c.near_m;
  EXPECT_THROW(DepthRenderer{c}, std::invalid_argument);
  EXPECT_NO_THROW(DepthRenderer{CameraConfig{}});
}

TEST(DepthRenderer, BadTriangleIndexThrows) {
  DepthRenderer r(referenceCamera());
  TriangleMesh m = makeBoxMesh(Eigen::Vector3d::Ones());
  m.triangles.back() = Eigen::Vector3i(0, 1, 8);
  EXPECT_THROW(r.setScene(m), std::invalid_argument);
  EXPECT_EQ(r.camera(), referenceCamera());
}

}  // namespace
}  // namespace apm::sim
