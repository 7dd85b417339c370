// One full ActPerMoMa planning step (integrate + detect + goals + A* + IG + reachability, with
// the TIAGo++ executability check of robot/ when the robot library is built) on the
// first frame of the rendered complex scene (seed 1), per-stage times as counters (ms, mean over
// iterations; median and maximum of the total). main() is bench/planner/main.cpp; it calls
// printStepTable() afterwards: per-stage medians of single-threaded and all-threads steps side
// by side, for the first step and for steps in grasp mode of an episode in the same scene.
// BM_PolicyStep_Detector: the first step with the geometric or the learnt detector.
// BM_PolicyStep_GraspMode: an episode's first step in grasp mode (stable grasps, J_exec), with
// and without the executability check, with AnalyticReach or the TIAGo++ map of cache/.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/io/vgn_weights.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"
#ifdef APM_BENCH_WITH_ROBOT
#include "apm/robot/reachability_io.hpp"
#include "apm/robot/tiago_executability.hpp"
#include "apm/robot/tiago_reachability.hpp"
#endif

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

// The TIAGo++ executability check (null without robot/): IK and arm capsules against the
// observed world; R comes from AnalyticReach, so both arms are tried.
std::shared_ptr<const apm::core::GraspExecutability> executability() {
#ifdef APM_BENCH_WITH_ROBOT
  static const auto loaded = apm::robot::TiagoModel::load();
  if (loaded.ok()) return std::make_shared<apm::robot::TiagoExecutability>(loaded.model, nullptr);
#endif
  return nullptr;
}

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
    apm::core::ActPerMoMaPolicy policy(f.target_W, reach, nullptr, cfg, executability());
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
    sum.exec_check_ms += t.exec_check_ms;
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
  state.counters["exec_check_ms"] = sum.exec_check_ms / n;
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

// The learnt detector as the policy factory builds it for ActPerMoMa (top grasps dropped before
// its NMS), with the shipped weights.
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

// The same first step with either detector (arg 0: geometric, 1: learnt), 1 thread: the
// detection's share of the step.
void BM_PolicyStep_Detector(benchmark::State& state) {
  const ComplexFrame& f = complexFrame();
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
  const auto reach = std::make_shared<AnalyticReach>();
  apm::core::ActPerMoMaConfig cfg;
  cfg.ig.num_threads = 1;
  double detect = 0.0, total = 0.0, grasps = 0.0;
  apm::core::StepSnapshot snap;
  for (auto _ : state) {
    state.PauseTiming();
    apm::core::ActPerMoMaPolicy policy(f.target_W, reach, detector, cfg, executability());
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

namespace apm::bench {
namespace {

constexpr double kCameraHeight_m = 1.2;

// A scene with a camera that follows the base, as tests/mapping does.
struct EpisodeWorld {
  sim::Scene scene;
  core::CameraConfig camera;
  std::unique_ptr<sim::DepthRenderer> renderer;

  EpisodeWorld(sim::SceneKind kind, std::uint64_t seed) {
    sim::SceneGenConfig cfg;
    cfg.kind = kind;
    cfg.seed = seed;
    scene = sim::generateScene(cfg);
    renderer = std::make_unique<sim::DepthRenderer>(camera);
    renderer->setScene(sim::sceneWorldMesh(scene));
  }
  core::Observation observe(const core::Pose2& base) const {
    core::Observation obs;
    obs.base = base;
    obs.T_W_C = core::lookAtCameraPose({base.x_m, base.y_m, kCameraHeight_m},
                                       scene.target_rough_box.center());
    obs.depth = renderer->render(obs.T_W_C);
    obs.intrinsics = camera.intrinsics;
    return obs;
  }
  core::Pose2 start() const {
    core::Pose2 p = scene.robot_start;
    const Eigen::Vector2d d = scene.target_rough_box.center().head<2>() - p.position();
    p.yaw_rad = std::atan2(d.y(), d.x());
    return p;
  }
};

core::ActPerMoMaConfig tableConfig(int threads) {
  core::ActPerMoMaConfig cfg;
  cfg.astar.max_time_per_goal_s = 0.0;  // no wall-clock budget: the same episode in every run
  cfg.ig.num_threads = threads;
  cfg.perception.tsdf.num_threads = threads;
  return cfg;
}

// "exec check" is part of "reachability" (the J_exec stage), shown on its own.
constexpr int kStages = 8;
constexpr std::array<const char*, kStages> kStageNames = {
    "integrate", "detect", "goals", "A*", "IG", "reachability", "exec check", "total"};
std::array<double, kStages> stages(const core::StageTimings& t) {
  return {t.integrate_ms, t.detect_ms, t.goals_ms, t.astar_ms,
          t.ig_ms,        t.reach_ms,  t.exec_check_ms, t.total_ms};
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

// Per-stage times of one step over repetitions.
struct StageSamples {
  std::array<std::vector<double>, kStages> ms;
  void add(const core::StageTimings& t) {
    const auto s = stages(t);
    for (int i = 0; i < kStages; ++i) ms[static_cast<std::size_t>(i)].push_back(s[static_cast<std::size_t>(i)]);
  }
};

struct Scenario {
  std::string title;
  int step = 0;  // index into the episode's observations
  StageSamples one, all;
};

void printScenario(const Scenario& sc, int all_threads) {
  std::printf("\n  %s\n", sc.title.c_str());
  std::printf("    %-14s %20s %26s %8s\n", "stage", "1 thread median ms",
              ("all threads (" + std::to_string(all_threads) + ") median ms").c_str(), "ratio");
  for (int i = 0; i < kStages; ++i) {
    const double a = quantile(sc.one.ms[static_cast<std::size_t>(i)], 0.5);
    const double b = quantile(sc.all.ms[static_cast<std::size_t>(i)], 0.5);
    if (b >= 0.001)
      std::printf("    %-14s %20.3f %26.3f %7.2fx\n", kStageNames[static_cast<std::size_t>(i)], a, b, a / b);
    else
      std::printf("    %-14s %20.3f %26.3f %8s\n", kStageNames[static_cast<std::size_t>(i)], a, b, "-");
  }
  const auto& t1 = sc.one.ms[kStages - 1];
  const auto& tn = sc.all.ms[kStages - 1];
  std::printf("    %-14s %20s %26s\n", "total", "median / p95 / max", "median / p95 / max");
  const auto triple = [](const std::vector<double>& v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f / %.2f / %.2f", quantile(v, 0.5), quantile(v, 0.95),
                  quantile(v, 1.0));
    return std::string(buf);
  };
  std::printf("    %-14s %20s %26s\n", "", triple(t1).c_str(), triple(tn).c_str());
}


// The table: an episode of a scene is run once to record its observations
// (the camera follows the base); then a single-threaded and an all-threads policy replay it
// `reps` times each, alternately, reset() before every replay (the same decisions each time,
// checked), and the chosen steps' stage times are collected. One replay per policy before the
// timed ones warms them: one-time costs of a new policy (first touch of its buffers, the TSDF's
// per-pixel ray factors) are left out, as for a policy reused across episodes; the first step of
// a fresh policy is what BM_PolicyStep_Complex measures.
// The episode's observations and snapshots, policy single-threaded.
struct RecordedEpisode {
  std::vector<core::Observation> observations;
  std::vector<core::StepSnapshot> snaps;
  [[nodiscard]] int firstGraspMode() const {
    for (std::size_t s = 0; s < snaps.size(); ++s)
      if (snaps[s].mode == core::GoalMode::Grasp) return static_cast<int>(s);
    return -1;
  }
};

RecordedEpisode recordEpisode(const EpisodeWorld& world,
                              const std::shared_ptr<const core::ReachabilitySource>& reach,
                              const core::ActPerMoMaConfig& cfg = tableConfig(1),
                              std::shared_ptr<const core::GraspExecutability> exec = executability()) {
  RecordedEpisode e;
  core::ActPerMoMaPolicy policy(world.scene.target_rough_box, reach, nullptr, cfg, std::move(exec));
  core::Pose2 base = world.start();
  for (int s = 0; s < 30; ++s) {
    e.observations.push_back(world.observe(base));
    core::StepSnapshot snap;
    const core::Decision d = policy.step(e.observations.back(), snap);
    e.snaps.push_back(snap);
    if (d.kind != core::DecisionKind::Move) break;
    base = d.next_base_W;
  }
  return e;
}

void printStepTableFor(sim::SceneKind kind, std::uint64_t seed) {
  const EpisodeWorld world(kind, seed);
  const auto reach = std::make_shared<AnalyticReach>();
  const int all_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int reps = 30;
  const core::Aabb& target = world.scene.target_rough_box;

  const RecordedEpisode recorded = recordEpisode(world, reach);
  const std::vector<core::Observation>& observations = recorded.observations;
  const std::vector<core::StepSnapshot>& snaps = recorded.snaps;
  std::vector<Scenario> scenarios;
  scenarios.push_back({"step 0 (first view, explore mode)", 0, {}, {}});
  const int first_grasp_mode = recorded.firstGraspMode();
  const int last = static_cast<int>(snaps.size()) - 1;
  if (first_grasp_mode >= 0) {
    scenarios.push_back({"step " + std::to_string(first_grasp_mode) +
                             " (first step in grasp mode: J_exec computed)",
                         first_grasp_mode, {}, {}});
    if (last != first_grasp_mode)
      scenarios.push_back({"step " + std::to_string(last) + " (last step: " +
                               core::toString(snaps.back().decision.kind) + " decided, grasp mode)",
                           last, {}, {}});
  }

  std::array<core::ActPerMoMaPolicy, 2> policies = {
      core::ActPerMoMaPolicy(target, reach, nullptr, tableConfig(1), executability()),
      core::ActPerMoMaPolicy(target, reach, nullptr, tableConfig(all_threads), executability())};
  bool same_decisions = true;
  for (int r = -1; r < reps; ++r)
    for (int v = 0; v < 2; ++v) {
      core::ActPerMoMaPolicy& policy = policies[static_cast<std::size_t>(v)];
      policy.reset();
      for (std::size_t s = 0; s < observations.size(); ++s) {
        core::StepSnapshot snap;
        const core::Decision d = policy.step(observations[s], snap);
        const core::StepSnapshot& ref = snaps[s];
        same_decisions = same_decisions && d.kind == ref.decision.kind &&
                         d.next_base_W == ref.decision.next_base_W &&
                         d.grasp_index == ref.decision.grasp_index &&
                         snap.chosen_path == ref.chosen_path;
        if (r < 0) continue;  // warm-up replay
        for (Scenario& sc : scenarios)
          if (sc.step == static_cast<int>(s)) (v == 0 ? sc.one : sc.all).add(snap.timings);
      }
    }

  std::printf("\nPlanning step, per stage (%s scene seed %llu, an episode of %zu steps%s; each "
              "step timed in %d replays of the episode per thread count; ms)\n",
              sim::sceneKindName(kind), static_cast<unsigned long long>(seed), snaps.size(),
              first_grasp_mode >= 0 ? "" : ", grasp mode never reached: no reachability step",
              reps);
  for (const Scenario& sc : scenarios) printScenario(sc, all_threads);
  std::printf("\n  decisions in every replay equal the episode's (1 and %d threads): %s\n",
              all_threads, same_decisions ? "yes" : "NO");
  std::fflush(stdout);
}

// The first simple-scene seed from 1 whose episode reaches grasp mode, so the table shows the
// J_exec stages (reachability and the arm's executability check) too.
std::uint64_t firstSimpleSeedWithGraspMode() {
  const auto reach = std::make_shared<AnalyticReach>();
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    if (recordEpisode(EpisodeWorld(sim::SceneKind::Simple, seed), reach).firstGraspMode() >= 0)
      return seed;
  return 1;
}

// The TIAGo++ reachability map of the source tree's cache/ (scripts/serve builds it there); null
// when it is absent or robot/ is not built.
std::shared_ptr<const robot::ReachabilityMap> tiagoMap() {
#ifdef APM_BENCH_WITH_ROBOT
  static const auto map = []() -> std::shared_ptr<const robot::ReachabilityMap> {
    const std::string path = std::string(APM_SOURCE_DIR) + "/cache/reachability_tiago_dual.bin";
    if (!std::filesystem::exists(path)) return nullptr;
    robot::ReachabilityLoadResult loaded = robot::loadReachabilityMap(path);
    if (!loaded.ok()) return nullptr;
    return std::make_shared<const robot::ReachabilityMap>(std::move(loaded.map));
  }();
  return map;
#else
  return nullptr;
#endif
}

// The ports of a grasp-mode step: AnalyticReach with the map-less check (both arms tried), or
// the TIAGo++ map for both, as episodes use them (null when the map is missing).
struct GraspModePorts {
  std::shared_ptr<const core::ReachabilitySource> reach;
  std::shared_ptr<const core::GraspExecutability> exec;
};
GraspModePorts graspModePorts(bool tiago_map) {
  if (!tiago_map) return {std::make_shared<AnalyticReach>(), executability()};
#ifdef APM_BENCH_WITH_ROBOT
  static const auto loaded = robot::TiagoModel::load();
  if (const auto map = tiagoMap(); map && loaded.ok())
    return {std::make_shared<robot::TiagoReachability>(map),
            std::make_shared<robot::TiagoExecutability>(loaded.model, map)};
#endif
  return {};
}

// An episode's observations up to its first step in grasp mode (stable grasps, J_exec computed),
// in the first simple-scene seed from 1 that gets there with these ports and config.
struct GraspModeFrame {
  core::Aabb target_W;
  std::vector<core::Observation> observations;  // the last one is the grasp-mode step's
  std::uint64_t seed = 0;
};
std::optional<GraspModeFrame> graspModeFrame(const GraspModePorts& ports,
                                             const core::ActPerMoMaConfig& cfg) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const EpisodeWorld world(sim::SceneKind::Simple, seed);
    RecordedEpisode e = recordEpisode(world, ports.reach, cfg, ports.exec);
    const int step = e.firstGraspMode();
    if (step < 0) continue;
    e.observations.resize(static_cast<std::size_t>(step) + 1);
    return GraspModeFrame{world.scene.target_rough_box, std::move(e.observations), seed};
  }
  return std::nullopt;
}

// Recorded once per configuration (Google Benchmark runs a case several times).
const std::optional<GraspModeFrame>& cachedGraspModeFrame(bool tiago_map,
                                                          const core::ActPerMoMaConfig& cfg) {
  static std::map<std::pair<bool, bool>, std::optional<GraspModeFrame>> frames;
  const auto key = std::make_pair(cfg.exec_check.enabled, tiago_map);
  if (!frames.contains(key)) frames[key] = graspModeFrame(graspModePorts(tiago_map), cfg);
  return frames[key];
}

// Per-stage means over the iterations (ms), and the total's median and maximum.
void setStageCounters(benchmark::State& state, const std::array<double, kStages>& sum,
                      const std::vector<double>& totals) {
  const auto n = static_cast<double>(state.iterations());
  const std::array<const char*, kStages> keys = {"integrate_ms", "detect_ms", "goals_ms",
                                                 "astar_ms",     "ig_ms",     "reach_ms",
                                                 "exec_check_ms", "total_ms"};
  for (std::size_t k = 0; k < keys.size(); ++k) state.counters[keys[k]] = sum[k] / n;
  state.counters["total_med_ms"] = quantile(totals, 0.5);
  state.counters["total_max_ms"] = quantile(totals, 1.0);
}

// The first grasp-mode step of an episode (see graspModeFrame), 1 thread, each iteration with a
// fresh policy and ports' state that replays the steps before it untimed. Args: exec_check
// (ActPerMoMaConfig::exec_check.enabled), tiago_map (0: AnalyticReach, 1: the TIAGo++ map in
// cache/ for reachability and the check, skipped when absent).
void BM_PolicyStep_GraspMode(benchmark::State& state) {
  core::ActPerMoMaConfig cfg = tableConfig(1);
  cfg.exec_check.enabled = state.range(0) == 1;
  const bool tiago_map = state.range(1) == 1;
  if (!graspModePorts(tiago_map).reach) {
    state.SkipWithError("no reachability map in cache/ (scripts/serve builds it)");
    return;
  }
  const std::optional<GraspModeFrame>& frame = cachedGraspModeFrame(tiago_map, cfg);
  if (!frame) {
    state.SkipWithError("no simple-scene seed in 1..20 reaches grasp mode");
    return;
  }
  const std::size_t last = frame->observations.size() - 1;
  std::array<double, kStages> sum{};
  std::vector<double> totals;
  core::StepSnapshot snap;
  for (auto _ : state) {
    state.PauseTiming();
    const GraspModePorts ports = graspModePorts(tiago_map);
    core::ActPerMoMaPolicy policy(frame->target_W, ports.reach, nullptr, cfg, ports.exec);
    for (std::size_t s = 0; s < last; ++s) (void)policy.step(frame->observations[s], snap);
    state.ResumeTiming();
    const core::Decision d = policy.step(frame->observations[last], snap);
    benchmark::DoNotOptimize(d.next_base_W.x_m);
    const std::array<double, kStages> t = stages(snap.timings);
    for (std::size_t k = 0; k < t.size(); ++k) sum[k] += t[k];
    totals.push_back(snap.timings.total_ms);
  }
  setStageCounters(state, sum, totals);
  state.counters["paths"] = static_cast<double>(snap.paths.size());
  state.counters["stable"] = static_cast<double>(
      std::count_if(snap.grasps.begin(), snap.grasps.end(), [](const auto& g) { return g.stable; }));
  state.counters["step"] = static_cast<double>(last);
  state.counters["chosen"] = static_cast<double>(snap.chosen_path);
  state.SetLabel("simple seed " + std::to_string(frame->seed) + ", " +
                 core::toString(snap.decision.kind) + " decided");
}
BENCHMARK(BM_PolicyStep_GraspMode)
    ->ArgNames({"exec_check", "tiago_map"})
    ->Args({1, 0})->Args({0, 0})->Args({1, 1})->Args({0, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

void printStepTable() {
  printStepTableFor(sim::SceneKind::Complex, 1);
  printStepTableFor(sim::SceneKind::Simple, firstSimpleSeedWithGraspMode());
}

}  // namespace apm::bench
