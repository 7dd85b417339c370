// The colour camera: a shaded box shows its colour where it projects and the background
// elsewhere, the image follows each call's size, lines drawn on top stay visible behind
// geometry, the same draw gives the same bytes, and the renderer refuses another thread.
#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "apm/core/look_at.hpp"
#include "apm/sim/color_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

Eigen::Vector3i pixel(const RgbImage& img, int u, int v) {
  const std::size_t i = (static_cast<std::size_t>(v) * static_cast<std::size_t>(img.width_px) +
                         static_cast<std::size_t>(u)) * 3u;
  return {img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
}

core::CameraConfig camera(int w, int h) {
  core::CameraConfig c;
  c.intrinsics = intrinsicsForFov(w, h, 1.0);
  c.near_m = 0.1;
  c.far_m = 20.0;
  return c;
}

// A red 0.4 m cube at the origin, seen from 2 m along -x, slightly above.
DrawList redCube() {
  auto tris = std::make_shared<ShadedTriangles>();
  shadeMesh(makeBoxMesh({0.4, 0.4, 0.4}), {0.9f, 0.1f, 0.1f}, *tris);
  DrawList d;
  d.triangles.push_back(tris);
  return d;
}

const Eigen::Isometry3d kView = core::lookAtCameraPose({-2.0, 0.0, 0.5}, {0.0, 0.0, 0.0});

TEST(ColorRenderer, ShowsTheMeshColourWhereItProjectsAndTheBackgroundElsewhere) {
  ColorRenderer r;
  const DrawList d = redCube();
  const RgbImage img = r.render(camera(160, 120), kView, d);
  ASSERT_EQ(img.width_px, 160);
  ASSERT_EQ(img.height_px, 120);
  ASSERT_EQ(img.rgb.size(), 160u * 120u * 3u);
  const Eigen::Vector3i centre = pixel(img, 80, 60);
  EXPECT_GT(centre.x(), 100);
  EXPECT_LT(centre.y(), 40);
  EXPECT_LT(centre.z(), 40);
  const Eigen::Vector3i corner = pixel(img, 2, 2);
  const Eigen::Vector3f bg = d.background * 255.0f;
  EXPECT_NEAR(corner.x(), bg.x(), 1.0);
  EXPECT_NEAR(corner.y(), bg.y(), 1.0);
  EXPECT_NEAR(corner.z(), bg.z(), 1.0);
}

TEST(ColorRenderer, FacesFacingTheLightAreBrighter) {
  ColorRenderer r;
  // From above, the top face (normal +z) is lit more than the side faces seen from the side.
  const DrawList d = redCube();
  const RgbImage top = r.render(camera(64, 64), core::lookAtCameraPose({-0.3, 0.0, 3.0}, {0, 0, 0}), d);
  const RgbImage side = r.render(camera(64, 64), core::lookAtCameraPose({-3.0, 0.0, 0.01}, {0, 0, 0}), d);
  EXPECT_GT(pixel(top, 32, 32).x(), pixel(side, 32, 32).x());
}

TEST(ColorRenderer, FollowsEachCallsSize) {
  ColorRenderer r;
  const DrawList d = redCube();
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{33, 17}, std::pair{640, 480}}) {
    const RgbImage img = r.render(camera(w, h), kView, d);
    EXPECT_EQ(img.width_px, w);
    EXPECT_EQ(img.height_px, h);
    EXPECT_EQ(img.rgb.size(), static_cast<std::size_t>(w * h * 3));
    EXPECT_GT(pixel(img, w / 2, h / 2).x(), 100) << w << "x" << h;
  }
}

TEST(ColorRenderer, LinesOnTopShowThroughGeometryAndOthersAreHidden) {
  ColorRenderer r;
  DrawList d = redCube();
  LineBatch hidden;  // behind the cube (x = +1), blue
  hidden.width_px = 5.0f;
  hidden.add({1.0, 0.0, -0.5}, {1.0, 0.0, 0.5}, {0.0f, 0.0f, 1.0f});
  d.lines.push_back(hidden);
  const RgbImage behind = r.render(camera(160, 120), kView, d);
  EXPECT_LT(pixel(behind, 80, 60).z(), 60);  // still the red face
  d.lines.back().on_top = true;
  const RgbImage over = r.render(camera(160, 120), kView, d);
  EXPECT_EQ(pixel(over, 80, 60), Eigen::Vector3i(0, 0, 255));
}

TEST(ColorRenderer, PointsHaveTheirSizeInPixels) {
  ColorRenderer r;
  DrawList d;
  PointBatch p;
  p.size_px = 9.0f;
  p.add({0.0, 0.0, 0.0}, {0.0f, 1.0f, 0.0f});
  d.points.push_back(p);
  const RgbImage img = r.render(camera(160, 120), kView, d);
  int green = 0;
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) green += pixel(img, u, v) == Eigen::Vector3i(0, 255, 0);
  EXPECT_GE(green, 64);
  EXPECT_LE(green, 100);
}

TEST(ColorRenderer, TheSameDrawGivesTheSameBytes) {
  ColorRenderer r;
  const DrawList d = redCube();
  const RgbImage a = r.render(camera(200, 150), kView, d);
  (void)r.render(camera(50, 50), core::lookAtCameraPose({0.0, -2.0, 1.0}, {0, 0, 0}), d);
  const RgbImage b = r.render(camera(200, 150), kView, d);
  EXPECT_EQ(a.rgb, b.rgb);
  ColorRenderer other;
  EXPECT_EQ(other.render(camera(200, 150), kView, d).rgb, a.rgb);
}

TEST(ColorRenderer, RefusesAnotherThreadAndBadInput) {
  ColorRenderer r;
  const DrawList d = redCube();
  bool threw = false;
  std::thread t([&] {
    try {
      (void)r.render(camera(32, 32), kView, d);
    } catch (const std::logic_error&) {
      threw = true;
    }
  });
  t.join();
  EXPECT_TRUE(threw);
  core::CameraConfig bad = camera(32, 32);
  bad.far_m = 0.01;
  EXPECT_THROW((void)r.render(bad, kView, d), std::invalid_argument);
  DrawList broken;
  auto tris = std::make_shared<ShadedTriangles>();
  tris->vertices_W.resize(3);  // no colour
  broken.triangles.push_back(tris);
  EXPECT_THROW((void)r.render(camera(32, 32), kView, broken), std::invalid_argument);
  core::TriangleMesh mesh;
  mesh.vertices.resize(2);
  mesh.triangles.push_back({0, 1, 2});
  ShadedTriangles out;
  EXPECT_THROW(shadeMesh(mesh, {1, 1, 1}, out), std::invalid_argument);
}

}  // namespace
}  // namespace apm::sim
