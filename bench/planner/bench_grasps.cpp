// Grasp detection on rendered TSDFs (the target region, 40^3 voxels): a gelatin-box-sized box
// and a can from six robot-like views, and the box from one view. Registrations only; main() is
// bench/planner/main.cpp.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/grasp_stability.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace {

using apm::core::Aabb;
using apm::core::TsdfVolume;

struct GraspScene {
  TsdfVolume tsdf;
  Aabb target_W;
};

// An object of the given height on a table at z = 0.75, seen from `views` cameras 0.9 m away at
// 1.15 / 1.35 m.
GraspScene renderScene(const apm::core::TriangleMesh& object_O, double height_m, int views) {
  constexpr double kTableZ = 0.75;
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  T_W_O.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_O.translation() = Eigen::Vector3d(1.0, 0.5, kTableZ + 0.5 * height_m);
  Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
  T_table.translation() = Eigen::Vector3d(1.0, 0.5, kTableZ);
  apm::core::TriangleMesh mesh = apm::sim::makePlaneMesh(1.5).transformed(T_table);
  const apm::core::TriangleMesh object_W = object_O.transformed(T_W_O);
  mesh.append(object_W);
  Aabb box{object_W.vertices.front().cast<double>(), object_W.vertices.front().cast<double>()};
  for (const auto& v : object_W.vertices) box.extend(v.cast<double>());
  GraspScene s{TsdfVolume(TsdfVolume::Config{},
                          TsdfVolume::originForTarget(T_W_O.translation(), kTableZ)),
               box.inflated(Eigen::Vector3d::Constant(0.01))};
  const apm::core::CameraConfig camera;
  apm::sim::DepthRenderer renderer(camera);
  renderer.setScene(mesh);
  for (int i = 0; i < views; ++i) {
    const double a = 0.2 + 2.0 * std::numbers::pi * i / views;
    const Eigen::Vector3d eye(1.0 + 0.9 * std::cos(a), 0.5 + 0.9 * std::sin(a), i % 2 ? 1.15 : 1.35);
    const Eigen::Isometry3d T_W_C = apm::core::lookAtCameraPose(eye, T_W_O.translation());
    s.tsdf.integrate(renderer.render(T_W_C), camera.intrinsics, T_W_C);
  }
  return s;
}

const GraspScene& boxScene(int views) {
  static const GraspScene six = renderScene(apm::sim::makeBoxMesh({0.05, 0.07, 0.10}), 0.10, 6);
  static const GraspScene one = renderScene(apm::sim::makeBoxMesh({0.05, 0.07, 0.10}), 0.10, 1);
  return views == 1 ? one : six;
}

const GraspScene& canScene() {
  static const GraspScene s = renderScene(apm::sim::makeCylinderMesh(0.03, 0.11, 64), 0.11, 6);
  return s;
}

void runDetect(benchmark::State& state, const GraspScene& scene) {
  const apm::core::AntipodalGraspDetector detector;
  apm::core::AntipodalGraspDetector::Detail detail;
  std::size_t grasps = 0;
  for (auto _ : state) {
    const auto out = detector.detect(scene.tsdf, scene.target_W, &detail);
    grasps = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["grasps"] = static_cast<double>(grasps);
  state.counters["contacts"] = static_cast<double>(detail.contacts);
  state.counters["pairs"] = static_cast<double>(detail.pairs);
}

void BM_GraspDetect_Box6Views(benchmark::State& state) { runDetect(state, boxScene(6)); }
void BM_GraspDetect_Box1View(benchmark::State& state) { runDetect(state, boxScene(1)); }
void BM_GraspDetect_Can6Views(benchmark::State& state) { runDetect(state, canScene()); }

void BM_GraspStability_Update(benchmark::State& state) {
  const auto grasps = apm::core::AntipodalGraspDetector().detect(boxScene(6).tsdf, boxScene(6).target_W);
  apm::core::GraspStabilityConfig cfg;
  cfg.window_steps = static_cast<int>(state.range(0));
  apm::core::GraspStabilityTracker tracker(cfg);
  for (auto _ : state) benchmark::DoNotOptimize(tracker.update(grasps).size());
}

}  // namespace

BENCHMARK(BM_GraspDetect_Box6Views)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraspDetect_Box1View)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraspDetect_Can6Views)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraspStability_Update)->Arg(1)->Arg(12)->Unit(benchmark::kMicrosecond);
