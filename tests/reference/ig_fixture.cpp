#include "ig_fixture.hpp"

#include <cmath>
#include <exception>
#include <numbers>

#include "apm/core/look_at.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::reference {

std::vector<Eigen::Isometry3d> candidateViews(const core::Aabb& box) {
  const Eigen::Vector3d c = box.center();
  const double r = 0.5 * box.size().z() + 1.9;
  std::vector<Eigen::Isometry3d> views;
  for (const double h : {1.08, 1.42})
    for (int a = 0; a < 18; ++a) {
      const double phi = a * std::numbers::pi / 9.0;
      const double dz = h - c.z();
      const double rho = std::sqrt(std::max(0.0, r * r - dz * dz));
      views.push_back(core::lookAtCameraPose(
          c + Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), dz), c));
    }
  return views;
}

IgFixture makeIgFixture() {
  IgFixture f;
  try {
    sim::SceneGenConfig sc;
    sc.kind = sim::SceneKind::Complex;
    sc.seed = 1;
    const sim::Scene scene = sim::generateScene(sc);
    f.rough = scene.target_rough_box;
    const Eigen::Vector3d target = f.rough.center();
    f.volume.reset(core::TsdfVolume::originForTarget(target, f.rough.min_m.z()));
    core::CameraConfig camera;
    f.intrinsics = camera.intrinsics;
    sim::DepthRenderer renderer(camera);
    renderer.setScene(sim::sceneWorldMesh(scene));
    const double bearing = std::atan2(-target.y(), -target.x());  // towards the start pose
    for (const double off_deg : {-25.0, 0.0, 25.0}) {
      const double a = bearing + off_deg * std::numbers::pi / 180.0;
      const Eigen::Vector3d eye(target.x() + 2.0 * std::cos(a), target.y() + 2.0 * std::sin(a), 1.2);
      const Eigen::Isometry3d T_W_C = core::lookAtCameraPose(eye, target);
      f.volume.integrate(renderer.render(T_W_C), f.intrinsics, T_W_C);
    }
    f.views = candidateViews(f.rough);
  } catch (const std::exception& e) {
    f.error = e.what();
  }
  return f;
}

std::vector<Eigen::Isometry3d> randomViewsAround(const core::Aabb& box, int count, core::Rng& rng) {
  std::vector<Eigen::Isometry3d> views;
  const Eigen::Vector3d c = box.center();
  while (static_cast<int>(views.size()) < count) {
    const Eigen::Vector3d eye = c + Eigen::Vector3d(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5),
                                                    rng.uniform(-0.6, 1.0));
    if ((eye - c).head<2>().norm() < 0.3) continue;
    const Eigen::Vector3d look = c + Eigen::Vector3d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                                     rng.uniform(-0.1, 0.1));
    views.push_back(core::lookAtCameraPose(eye, look));
  }
  return views;
}

std::vector<Eigen::Isometry3d> viewsNearTheGrid(const core::Aabb& box, int count, core::Rng& rng) {
  std::vector<Eigen::Isometry3d> views;
  const Eigen::Vector3d c = box.center();
  while (static_cast<int>(views.size()) < count) {
    const Eigen::Vector3d eye = c + Eigen::Vector3d(rng.uniform(-0.18, 0.18), rng.uniform(-0.18, 0.18),
                                                    rng.uniform(-0.1, 0.25));
    if ((eye - c).norm() < 0.02) continue;
    const Eigen::Vector3d look = c + Eigen::Vector3d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                                     rng.uniform(-0.1, 0.1));
    if ((look - eye).norm() < 0.02) continue;
    views.push_back(core::lookAtCameraPose(eye, look));
  }
  return views;
}

}  // namespace apm::reference
