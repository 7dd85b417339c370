// One full ActPerMoMa planning step (integrate + detect + goals + A* + IG + reachability) on the
// first frame of the rendered complex scene (seed 1), per-stage times as counters (ms, mean over
// iterations; median and maximum of the total). Registrations only; main() is
// bench/planner/main.cpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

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

// Args: threads (TSDF integration and IG), ig_rule (1 = the policy's default pixel step per view,
// 0 = the reference's fixed-range step at every view: the IG cost before PixelStepRule::PerView),
// az_views (1 = views every 20 deg of azimuth along paths, 0 = the default every 0.4 m).
void BM_PolicyStep_Complex(benchmark::State& state) {
  const ComplexFrame& f = complexFrame();
  const auto reach = std::make_shared<AnalyticReach>();
  apm::core::ActPerMoMaConfig cfg;
  cfg.ig.num_threads = static_cast<int>(state.range(0));
  cfg.perception.tsdf.num_threads = static_cast<int>(state.range(0));
  if (state.range(1) == 0) cfg.ig.pixel_step_rule = apm::core::PixelStepRule::FixedRange;
  if (state.range(2) == 1) cfg.views.sampling = apm::core::ViewSampling::EveryAzimuthStep;
  apm::core::StageTimings sum;
  std::vector<double> totals;
  apm::core::StepSnapshot snap;
  for (auto _ : state) {
    state.PauseTiming();
    // A fresh policy per step: the step on the first frame, not a TSDF that keeps growing.
    apm::core::ActPerMoMaPolicy policy(f.target_W, reach, nullptr, cfg);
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
    totals.push_back(t.total_ms);
  }
  std::size_t views = 0;
  std::set<std::array<double, 3>> distinct;
  for (const auto& p : snap.paths) {
    views += p.views.size();
    for (const auto& v : p.views) {
      const Eigen::Vector3d t = v.T_W_C.translation();
      distinct.insert({t.x(), t.y(), t.z()});
    }
  }
  std::sort(totals.begin(), totals.end());
  const auto n = static_cast<double>(state.iterations());
  state.counters["integrate_ms"] = sum.integrate_ms / n;
  state.counters["detect_ms"] = sum.detect_ms / n;
  state.counters["goals_ms"] = sum.goals_ms / n;
  state.counters["astar_ms"] = sum.astar_ms / n;
  state.counters["ig_ms"] = sum.ig_ms / n;
  state.counters["reach_ms"] = sum.reach_ms / n;
  state.counters["total_ms"] = sum.total_ms / n;
  state.counters["total_med_ms"] = totals.empty() ? 0.0 : totals[totals.size() / 2];
  state.counters["total_max_ms"] = totals.empty() ? 0.0 : totals.back();
  state.counters["paths"] = static_cast<double>(snap.paths.size());
  state.counters["views"] = static_cast<double>(views);
  state.counters["distinct"] = static_cast<double>(distinct.size());
  state.counters["chosen"] = static_cast<double>(snap.chosen_path);
}
BENCHMARK(BM_PolicyStep_Complex)
    ->ArgNames({"threads", "ig_rule", "az_views"})
    ->Args({1, 0, 0})->Args({1, 1, 0})->Args({1, 1, 1})
    ->Args({2, 0, 0})->Args({2, 1, 0})->Args({2, 1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
