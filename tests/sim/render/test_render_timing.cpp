// Prints render times of a ~20k-triangle tabletop scene (measured, not asserted).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

core::TriangleMesh tabletopScene() {
  using Eigen::Isometry3d;
  using Eigen::Vector3d;
  core::TriangleMesh scene = makePlaneMesh(10.0);
  auto at = [](double x, double y, double z) { return Isometry3d(Eigen::Translation3d(x, y, z)); };
  scene.append(makeBoxMesh(Vector3d(0.8, 1.2, 0.72)).transformed(at(2.0, 0.0, 0.36)));
  // About 20.6k triangles: 12 spheres of 32 segments (960 triangles each), 10 mugs (tubes,
  // 48 segments: 384 each), 6 cylinders (192 each) and 4 capsules (1024 each).
  for (int i = 0; i < 12; ++i) {
    const double x = 1.7 + 0.08 * (i % 4);
    const double y = -0.45 + 0.3 * (i / 4);
    scene.append(makeSphereMesh(0.03, 32).transformed(at(x, y, 0.75)));
    if (i < 10) {
      scene.append(makeTubeMesh(0.04, 0.036, 0.1, 0.008).transformed(at(x + 0.04, y + 0.12, 0.77)));
    }
  }
  for (int i = 0; i < 6; ++i) {
    scene.append(makeCylinderMesh(0.03, 0.12).transformed(at(2.3, -0.5 + 0.18 * i, 0.78)));
    if (i < 4) scene.append(makeCapsuleMesh(0.02, 0.08).transformed(at(1.65, -0.5 + 0.3 * i, 0.74)));
  }
  return scene;
}

void timeCamera(const core::CameraConfig& cam, const core::TriangleMesh& scene) {
  DepthRenderer r(cam);
  const auto t0 = std::chrono::steady_clock::now();
  r.setScene(scene);
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d eye(0.6, -0.3, 1.4);
  const Eigen::Vector3d z = (Eigen::Vector3d(2.0, 0.0, 0.75) - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  T.linear() << x, z.cross(x), z;
  T.translation() = eye;
  core::DepthImage img = r.render(T);  // warm-up
  int valid = 0;
  for (const float d : img.depth_m) valid += (d > 0.0f);
  constexpr int kFrames = 20;
  const auto t2 = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) img = r.render(T);
  const auto t3 = std::chrono::steady_clock::now();
  const double upload_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double frame_ms = std::chrono::duration<double, std::milli>(t3 - t2).count() / kFrames;
  std::printf("      %dx%d, %zu triangles: setScene %.2f ms, render %.2f ms/frame (%d valid px)\n",
              cam.intrinsics.width_px, cam.intrinsics.height_px, scene.triangles.size(), upload_ms,
              frame_ms, valid);
  EXPECT_GT(valid, 0);
}

TEST(RenderTiming, PrintsFrameTimes) {
  const core::TriangleMesh scene = tabletopScene();
  core::CameraConfig qvga;
  timeCamera(qvga, scene);
  core::CameraConfig vga;
  vga.intrinsics = {640, 480, 461.0, 461.0, 319.5, 239.5};
  timeCamera(vga, scene);
}

}  // namespace
}  // namespace apm::sim
