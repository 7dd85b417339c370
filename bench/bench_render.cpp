// The server's step renders (SimStepRenderer over OSMesa) on a real simulated episode of up to
// 30 steps: one render per view at 640x480 (the scene and, for tsdf, the volume already cached),
// the tsdf view with its TSDF rebuilt from all the episode's steps, and with one step integrated
// on top of the cached volume. The target: a render under 30 ms.
// The robot data and the map are found as every command finds them (data_paths.hpp):
//   build/bench/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <iostream>
#include <memory>
#include <string>

#include "apm/app/data_paths.hpp"
#include "apm/app/robot_data.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/app/sim_step_renderer.hpp"
#include "apm/io/png.hpp"
#include "apm/server/episode_manager.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace {

constexpr int kMaxSteps = 30;

// A manual episode stepped to its end or kMaxSteps, held by the manager for its log.
struct BenchEpisode {
  std::shared_ptr<apm::server::EpisodeManager> manager;
  std::string id;
  std::size_t steps = 0;

  apm::server::RenderInput input(const std::string& view, std::size_t step) const {
    apm::server::EpisodeLog log = manager->log(id);
    apm::server::RenderInput in;
    in.episode_id = id;
    in.request = log.request;
    in.result = manager->get(id)["result"];
    in.snapshots = log.snapshots;
    in.step = step;
    in.view = view;
    in.width_px = 640;
    in.height_px = 480;
    return in;
  }
};

// The longest of a few seeded random-policy episodes on complex scenes (the random policy seldom
// grasps early, so its episodes tend to spend the whole view budget).
const BenchEpisode& episode() {
  static const BenchEpisode e = [] {
    const auto runner = apm::app::makeEpisodeRunner(apm::app::resolveDataPaths(), std::cerr);
    BenchEpisode best;
    for (std::uint64_t seed = 1; seed <= 4 && best.steps < kMaxSteps; ++seed) {
      BenchEpisode b;
      b.manager = std::make_shared<apm::server::EpisodeManager>(
          std::make_shared<apm::app::SimEpisodeBackend>([runner] { return runner; }));
      apm::sim::SceneGenConfig scene = runner->config().scene;
      scene.kind = apm::sim::SceneKind::Complex;
      scene.seed = seed;
      apm::server::EpisodeRequest request;
      request.scene = apm::sim::sceneToJson(apm::sim::generateScene(scene));
      request.policy = "random";
      request.seed = seed;
      b.id = b.manager->create(request, {}, /*manual=*/true)["id"].get<std::string>();
      while (b.steps < kMaxSteps) {
        const auto view = b.manager->step(b.id);
        b.steps = view["steps"].get<std::size_t>();
        if (view["status"] != "paused") break;
      }
      if (b.steps > best.steps) best = b;
    }
    std::cerr << "bench_render: episode of " << best.steps << " steps\n";
    return best;
  }();
  return e;
}

void BM_RenderView(benchmark::State& state, const std::string& view) {
  const BenchEpisode& e = episode();
  apm::app::SimStepRenderer renderer;
  const apm::server::RenderInput in = e.input(view, e.steps - 1);
  benchmark::DoNotOptimize(renderer.renderPng(in));  // parse the scene, build the TSDF: cached
  for (auto _ : state) benchmark::DoNotOptimize(renderer.renderPng(in));
  state.counters["steps"] = static_cast<double>(e.steps);
}

// The whole TSDF rebuilt (every step's depth rendered and integrated) and drawn: a fresh id each
// time, so nothing is cached.
void BM_TsdfRebuildAllSteps(benchmark::State& state) {
  const BenchEpisode& e = episode();
  apm::app::SimStepRenderer renderer;
  apm::server::RenderInput in = e.input("tsdf", e.steps - 1);
  int n = 0;
  for (auto _ : state) {
    in.episode_id = "rebuild" + std::to_string(n++);
    benchmark::DoNotOptimize(renderer.renderPng(in));
  }
  state.counters["steps"] = static_cast<double>(e.steps);
}

// One step integrated onto the cached volume of the step before, and drawn.
void BM_TsdfOneMoreStep(benchmark::State& state) {
  const BenchEpisode& e = episode();
  apm::app::SimStepRenderer renderer;
  apm::server::RenderInput before = e.input("tsdf", e.steps - 2);
  apm::server::RenderInput last = e.input("tsdf", e.steps - 1);
  int n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    before.episode_id = last.episode_id = "step" + std::to_string(n++);
    benchmark::DoNotOptimize(renderer.renderPng(before));
    state.ResumeTiming();
    benchmark::DoNotOptimize(renderer.renderPng(last));
  }
}

// Renders run on the render thread: wall time is what counts.
BENCHMARK_CAPTURE(BM_RenderView, overview, std::string("overview"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderView, tsdf_cached, std::string("tsdf"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderView, ig, std::string("ig"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderView, paths, std::string("paths"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderView, depth, std::string("depth"))->Unit(benchmark::kMillisecond)->UseRealTime();
// The PNG encoding inside each render: the overview picture's pixels (decoded from its PNG)
// encoded again.
void BM_EncodeOverviewPng(benchmark::State& state) {
  const BenchEpisode& e = episode();
  apm::app::SimStepRenderer renderer;
  const std::vector<std::uint8_t> png = renderer.renderPng(e.input("overview", e.steps - 1));
  std::vector<std::uint8_t> idat;
  for (std::size_t pos = 8; pos + 12 <= png.size();) {
    const std::size_t len = (std::size_t(png[pos]) << 24) | (std::size_t(png[pos + 1]) << 16) |
                            (std::size_t(png[pos + 2]) << 8) | std::size_t(png[pos + 3]);
    if (std::string(png.begin() + std::ptrdiff_t(pos + 4), png.begin() + std::ptrdiff_t(pos + 8)) == "IDAT")
      idat.insert(idat.end(), png.begin() + std::ptrdiff_t(pos + 8), png.begin() + std::ptrdiff_t(pos + 8 + len));
    pos += len + 12;
  }
  std::vector<std::uint8_t> raw((640 * 3 + 1) * 480);
  uLongf raw_len = raw.size();
  if (uncompress(raw.data(), &raw_len, idat.data(), uLong(idat.size())) != Z_OK) {
    state.SkipWithError("cannot decode the overview PNG");
    return;
  }
  std::vector<std::uint8_t> rgb;
  for (std::size_t y = 0; y < 480; ++y)
    rgb.insert(rgb.end(), raw.begin() + std::ptrdiff_t(y * (640 * 3 + 1) + 1),
               raw.begin() + std::ptrdiff_t((y + 1) * (640 * 3 + 1)));
  for (auto _ : state) benchmark::DoNotOptimize(apm::io::encodePng(640, 480, apm::io::PngColor::Rgb8, rgb));
}

BENCHMARK(BM_EncodeOverviewPng)->Unit(benchmark::kMillisecond)->UseRealTime();
// Fixed counts: the untimed rebuild of BM_TsdfOneMoreStep would otherwise run for minutes.
BENCHMARK(BM_TsdfRebuildAllSteps)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_TsdfOneMoreStep)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

}  // namespace

BENCHMARK_MAIN();
