// One ActPerMoMa planning step with the learnt grasp detector (the shipped weights,
// models/vgn/actpermoma_vgn.vgnw) beside the same step with the geometric one, on the first frame
// of the rendered complex scene (seed 1): the detection's share of the step. Per-stage means as
// counters (ms), as BM_PolicyStep_Complex.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/io/vgn_weights.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene_generator.hpp"

namespace {

struct Frame {
  apm::core::Aabb target_W;
  apm::core::Observation obs;
};

const Frame& frame() {
  static const Frame f = [] {
    apm::sim::SceneGenConfig cfg;
    cfg.kind = apm::sim::SceneKind::Complex;
    cfg.seed = 1;
    const apm::sim::Scene scene = apm::sim::generateScene(cfg);
    const apm::core::CameraConfig camera;
    apm::sim::DepthRenderer renderer(camera);
    renderer.setScene(apm::sim::sceneWorldMesh(scene));
    Frame out;
    out.target_W = scene.target_rough_box;
    const Eigen::Vector3d c = out.target_W.center();
    out.obs.base = scene.robot_start;
    out.obs.base.yaw_rad = std::atan2(c.y() - out.obs.base.y_m, c.x() - out.obs.base.x_m);
    out.obs.T_W_C = apm::core::lookAtCameraPose({out.obs.base.x_m, out.obs.base.y_m, 1.2}, c);
    out.obs.depth = renderer.render(out.obs.T_W_C);
    out.obs.intrinsics = camera.intrinsics;
    return out;
  }();
  return f;
}

class AnyReach final : public apm::core::ReachabilitySource {
 public:
  double score(const Eigen::Isometry3d&, const apm::core::Pose2&) const override { return 1.0; }
};

// The detector as the policy factory builds it for ActPerMoMa (top grasps dropped before NMS).
std::shared_ptr<const apm::core::GraspDetector> learntDetector() {
  const std::filesystem::path weights =
      std::filesystem::path(APM_SOURCE_DIR) / "models" / "vgn" / "actpermoma_vgn.vgnw";
  const auto network =
      std::make_shared<const apm::core::VgnNetwork>(apm::io::readVgnWeights(weights.string()));
  apm::core::VgnGraspDetectorConfig c;
  c.reject_top_grasps = true;
  c.top_grasp_min_down_z = std::cos(std::numbers::pi / 4.0);
  return std::make_shared<const apm::core::VgnGraspDetector>(network, c);
}

// Arg: 0 = geometric detector, 1 = learnt.
void BM_PolicyStep_Detector(benchmark::State& state) {
  const Frame& f = frame();
  std::shared_ptr<const apm::core::GraspDetector> detector =
      std::make_shared<const apm::core::AntipodalGraspDetector>();
  if (state.range(0) == 1) {
    try {
      detector = learntDetector();
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  apm::core::ActPerMoMaConfig cfg;
  cfg.ig.num_threads = 1;
  double detect = 0.0, total = 0.0, grasps = 0.0;
  apm::core::StepSnapshot snap;
  for (auto _ : state) {
    state.PauseTiming();
    apm::core::ActPerMoMaPolicy policy(f.target_W, std::make_shared<AnyReach>(), detector, cfg);
    state.ResumeTiming();
    const apm::core::Decision d = policy.step(f.obs, snap);
    benchmark::DoNotOptimize(d.next_base_W.x_m);
    detect += snap.timings.detect_ms;
    total += snap.timings.total_ms;
    grasps += static_cast<double>(snap.grasps.size());
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["detect_ms"] = detect / n;
  state.counters["total_ms"] = total / n;
  state.counters["grasps"] = grasps / n;
  state.SetLabel(state.range(0) == 1 ? "learnt (vgn)" : "geometric");
}
BENCHMARK(BM_PolicyStep_Detector)->ArgName("vgn")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
