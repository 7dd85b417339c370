// One full ActPerMoMa planning step (integrate + detect + goals + A* + IG + reachability) on the
// first frame of the rendered complex scene (seed 1), per-stage times as counters (ms, mean over
// iterations). Registrations only; main() is bench/planner/main.cpp.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/look_at.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"

namespace {

// R = 1 within 0.45-0.85 m in front of the base (stands in for the TIAGo++ reachability map).
class AnalyticReach final : public apm::core::ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d& T_W_G, const apm::core::Pose2& base) const override {
    const Eigen::Vector3d p_B = base.toIsometry().inverse() * T_W_G.translation();
    const double d = p_B.head<2>().norm();
    return (p_B.x() > 0.0 && d >= 0.45 && d <= 0.85) ? 1.0 : 0.0;
  }
};

struct ComplexFrame {
  apm::core::Aabb target_W;
  apm::core::Observation obs;
};

const ComplexFrame& complexFrame() {
  static const ComplexFrame frame = [] {
    apm::sim::SceneGenConfig cfg;
    cfg.kind = apm::sim::SceneKind::Complex;
    cfg.seed = 1;
    const apm::sim::Scene scene = apm::sim::generateScene(cfg);
    const apm::core::CameraConfig camera;
    apm::sim::DepthRenderer renderer(camera);
    renderer.setScene(apm::sim::sceneWorldMesh(scene));
    ComplexFrame f;
    f.target_W = scene.target_rough_box;
    const Eigen::Vector3d c = f.target_W.center();
    f.obs.base = scene.robot_start;
    f.obs.base.yaw_rad = std::atan2(c.y() - f.obs.base.y_m, c.x() - f.obs.base.x_m);
    f.obs.T_W_C = apm::core::lookAtCameraPose({f.obs.base.x_m, f.obs.base.y_m, 1.2}, c);
    f.obs.depth = renderer.render(f.obs.T_W_C);
    f.obs.intrinsics = camera.intrinsics;
    return f;
  }();
  return frame;
}

void BM_PolicyStep_Complex(benchmark::State& state) {
  const ComplexFrame& f = complexFrame();
  const auto reach = std::make_shared<AnalyticReach>();
  apm::core::ActPerMoMaConfig cfg;
  cfg.ig.num_threads = static_cast<int>(state.range(0));
  cfg.perception.tsdf.num_threads = static_cast<int>(state.range(0));
  apm::core::StageTimings sum;
  std::size_t paths = 0;
  std::size_t views = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // A fresh policy per step: the step on the first frame, not a TSDF that keeps growing.
    apm::core::ActPerMoMaPolicy policy(f.target_W, reach, nullptr, cfg);
    apm::core::StepSnapshot snap;
    state.ResumeTiming();
    const apm::core::Decision d = policy.step(f.obs, snap);
    benchmark::DoNotOptimize(d.next_base_W.x_m);
    const auto& t = snap.timings;
    sum.integrate_ms += t.integrate_ms;
    sum.detect_ms += t.detect_ms;
    sum.goals_ms += t.goals_ms;
    sum.astar_ms += t.astar_ms;
    sum.ig_ms += t.ig_ms;
    sum.reach_ms += t.reach_ms;
    sum.total_ms += t.total_ms;
    paths = snap.paths.size();
    views = 0;
    for (const auto& p : snap.paths) views += p.views.size();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["integrate_ms"] = sum.integrate_ms / n;
  state.counters["detect_ms"] = sum.detect_ms / n;
  state.counters["goals_ms"] = sum.goals_ms / n;
  state.counters["astar_ms"] = sum.astar_ms / n;
  state.counters["ig_ms"] = sum.ig_ms / n;
  state.counters["reach_ms"] = sum.reach_ms / n;
  state.counters["total_ms"] = sum.total_ms / n;
  state.counters["paths"] = static_cast<double>(paths);
  state.counters["views"] = static_cast<double>(views);
}
BENCHMARK(BM_PolicyStep_Complex)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
