// The table top estimated from rendered depth images (support_plane.hpp): height and extent of
// a 0.77 m x 0.55 m table 0.50 m high (the reference's), with objects on it and a floor box of
// the same height beside it that must not be taken for the table.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "apm/core/look_at.hpp"
#include "apm/core/support_plane.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm {
namespace {

constexpr double kTableTop_m = 0.50;
constexpr double kHeightTolerance_m = 0.005;  // within one histogram bin of the true top
constexpr double kExtentTolerance_m = 0.10;   // the table's edges, at the coarse cells' scale
const Eigen::Vector3d kTableCentre(1.0, 0.0, kTableTop_m);
const Eigen::Vector2d kTableHalf(0.385, 0.275);

core::TriangleMesh box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = centre;
  return sim::makeBoxMesh(size).transformed(T);
}

struct TableScene {
  core::TriangleMesh mesh_W;
  core::Aabb rough_target_W;  // a 6 cm x 6 cm x 12 cm target, widened as the reference does
};

TableScene tableScene() {
  TableScene s;
  s.mesh_W = sim::makePlaneMesh(8.0);  // the floor
  s.mesh_W.append(box({0.77, 0.55, 0.50}, {kTableCentre.x(), kTableCentre.y(), 0.25}));
  s.mesh_W.append(box({0.06, 0.06, 0.12}, kTableCentre + Eigen::Vector3d(0.05, 0.0, 0.06)));
  s.mesh_W.append(box({0.07, 0.05, 0.09}, kTableCentre + Eigen::Vector3d(-0.1, 0.1, 0.045)));
  // A floor box as high as the table, 0.5 m beside it.
  s.mesh_W.append(box({0.3, 0.3, 0.50}, {kTableCentre.x(), -0.95, 0.25}));
  const Eigen::Vector3d t = kTableCentre + Eigen::Vector3d(0.05, 0.0, 0.0);
  s.rough_target_W = {t - Eigen::Vector3d(0.07, 0.07, 0.0), t + Eigen::Vector3d(0.07, 0.07, 0.22)};
  return s;
}

TEST(SupportPlane, TableTopFromRenderedDepth) {
  const TableScene scene = tableScene();
  const core::CameraConfig camera;
  sim::DepthRenderer renderer(camera);
  renderer.setScene(scene.mesh_W);
  core::SupportPlaneEstimator estimator(scene.rough_target_W);
  EXPECT_FALSE(estimator.estimate().has_value());  // nothing seen yet
  // Head-camera views (1.1-1.3 m high) 1.5 m from the target on a 60 deg arc.
  for (int i = 0; i < 3; ++i) {
    const double a = std::numbers::pi + (i - 1) * std::numbers::pi / 6.0;
    const Eigen::Vector3d eye = kTableCentre + Eigen::Vector3d(1.5 * std::cos(a), 1.5 * std::sin(a),
                                                               0.6 + 0.1 * i);
    const Eigen::Isometry3d T_W_C = core::lookAtCameraPose(eye, kTableCentre);
    estimator.integrate(renderer.render(T_W_C), camera.intrinsics, T_W_C);
  }
  const auto plane = estimator.estimate();
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(plane->height_m, kTableTop_m, kHeightTolerance_m);
  const Eigen::Vector2d lo = kTableCentre.head<2>() - kTableHalf;
  const Eigen::Vector2d hi = kTableCentre.head<2>() + kTableHalf;
  // The seen part of the table (its far corners may be hidden behind the objects).
  EXPECT_NEAR(plane->min_xy_m.x(), lo.x(), kExtentTolerance_m);
  EXPECT_NEAR(plane->min_xy_m.y(), lo.y(), kExtentTolerance_m);
  EXPECT_NEAR(plane->max_xy_m.y(), hi.y(), kExtentTolerance_m);
  EXPECT_LE(plane->max_xy_m.x(), hi.x() + kExtentTolerance_m);
  EXPECT_GE(plane->max_xy_m.x(), hi.x() - 0.3);
  // The floor box's top (same height) is not part of the table.
  EXPECT_GT(plane->min_xy_m.y(), -0.8 + kExtentTolerance_m);
}

}  // namespace
}  // namespace apm
