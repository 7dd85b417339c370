// Rear-side IG benchmarks on a fixed frame: the complex scene of seed 1, three rendered head
// camera views (2 m from the rough target, 1.2 m high) integrated into the target TSDF, then the
// reference's 36 candidate views (sphere of radius 0.5 * box height + 1.9 m, 18 azimuths x camera
// heights 1.08 m and 1.42 m). printIgSummary (called by main.cpp after the benchmarks) times ours
// against the per-ray reference (tests/reference/reference_ig.hpp) and prints the count agreement;
// ctest asserts it (tests/mapping/test_ig_matches_reference.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "apm/core/information_gain.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/random.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"
#include "ig_fixture.hpp"    // tests/reference
#include "reference_ig.hpp"  // tests/reference

namespace apm::bench {
namespace {

using reference::referenceRearSideIg;

using IgFrame = reference::IgFixture;

const IgFrame& frame() {
  static const IgFrame f = reference::makeIgFixture();
  return f;
}

std::vector<Eigen::Isometry3d> firstViews(std::size_t n) {
  const auto& v = frame().views;
  return {v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(n, v.size()))};
}

void BM_IG_Prepare(benchmark::State& state) {
  const IgFrame& f = frame();
  if (!f.error.empty()) return state.SkipWithError(f.error.c_str());
  for (auto _ : state) {
    core::RearSideInformationGain ig(f.volume, f.rough);
    benchmark::DoNotOptimize(ig.countableVoxels());
  }
}
BENCHMARK(BM_IG_Prepare)->Unit(benchmark::kMicrosecond);

// Views scored with a prepared scorer; range(1) threads.
void BM_IG_View(benchmark::State& state) {
  const IgFrame& f = frame();
  if (!f.error.empty()) return state.SkipWithError(f.error.c_str());
  const core::RearSideInformationGain ig(f.volume, f.rough);
  const auto views = firstViews(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ig.gains(views, f.intrinsics, static_cast<int>(state.range(1))));
  state.counters["views"] = static_cast<double>(views.size());
}
BENCHMARK(BM_IG_View)->ArgNames({"views", "threads"})->Args({1, 1})->Args({18, 1})->Args({36, 1})
    ->Args({36, 2})->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_IG_Reference(benchmark::State& state) {
  const IgFrame& f = frame();
  if (!f.error.empty()) return state.SkipWithError(f.error.c_str());
  const auto views = firstViews(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    for (const auto& v : views) benchmark::DoNotOptimize(referenceRearSideIg(f.volume, f.rough, v, f.intrinsics));
}
BENCHMARK(BM_IG_Reference)->ArgNames({"views"})->Arg(1)->Arg(36)->Unit(benchmark::kMicrosecond);

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Median over repeats of fn's wall time and main-thread CPU time, in ms.
template <class Fn>
std::pair<double, double> medianMs(int repeats, Fn&& fn) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuMs();
    fn();
    cpu.push_back(threadCpuMs() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace

void printIgSummary() {
  const IgFrame& f = frame();
  std::printf("\nRear-side IG (complex scene seed 1, 3 integrated views, %zu candidate views)\n",
              f.views.size());
  if (!f.error.empty()) {
    std::printf("  frame unavailable: %s\n", f.error.c_str());
    return;
  }
  const core::RearSideInformationGain ig(f.volume, f.rough);
  std::printf("  TSDF: %zu of %zu voxels observed; %lld countable (-1 < tsdf < 0 in the widened box)\n",
              f.volume.observedCount(), f.volume.voxelCount(),
              static_cast<long long>(ig.countableVoxels()));

  // Counts: the 36 candidates, then random views around the box (a wider check of the rule).
  const auto ours = ig.gains(f.views, f.intrinsics, 1);
  std::vector<std::int64_t> ref;
  for (const auto& v : f.views) ref.push_back(referenceRearSideIg(f.volume, f.rough, v, f.intrinsics));
  std::size_t same = 0;
  for (std::size_t n = 0; n < ours.size(); ++n) same += ours[n] == ref[n] ? 1 : 0;
  std::printf("  IG per view (ours):");
  for (const auto g : ours) std::printf(" %lld", static_cast<long long>(g));
  std::printf("\n  identical counts: %zu / %zu views -> %s\n", same, ours.size(),
              same == ours.size() ? "yes" : "NO");
  core::Rng rng(7);
  const auto random_views = reference::randomViewsAround(f.rough, 200, rng);
  const auto ours_random = ig.gains(random_views, f.intrinsics, 1);
  std::size_t same_random = 0, nonzero_random = 0;
  for (std::size_t n = 0; n < random_views.size(); ++n) {
    same_random += ours_random[n] == referenceRearSideIg(f.volume, f.rough, random_views[n], f.intrinsics);
    nonzero_random += ours_random[n] > 0;
  }
  std::printf("  identical counts on %zu random views (%zu with IG > 0): %zu -> %s\n",
              random_views.size(), nonzero_random, same_random,
              same_random == random_views.size() ? "yes" : "NO");
  // Cameras in and next to the grid (0.3 m cube around the box): for many of them (about 40%)
  // blocks of the grid lie behind the camera, which the ray-range splatting cannot handle, so
  // they take the slab-test path.
  const auto near_views = reference::viewsNearTheGrid(f.rough, 150, rng);
  const auto ours_near = ig.gains(near_views, f.intrinsics, 1);
  std::size_t same_near = 0, nonzero_near = 0;
  for (std::size_t n = 0; n < near_views.size(); ++n) {
    same_near += ours_near[n] == referenceRearSideIg(f.volume, f.rough, near_views[n], f.intrinsics);
    nonzero_near += ours_near[n] > 0;
  }
  std::printf("  identical counts on %zu views from in or next to the grid (%zu with IG > 0): %zu -> %s\n",
              near_views.size(), nonzero_near, same_near,
              same_near == near_views.size() ? "yes" : "NO");

  // Timings (median of repeats; wall / main-thread CPU).
  const int reps = 21;
  const auto one = firstViews(1);
  const auto [ours1, ours1_cpu] = medianMs(reps * 10, [&] { benchmark::DoNotOptimize(ig.gains(one, f.intrinsics, 1)); });
  const auto [ours36, ours36_cpu] = medianMs(reps, [&] { benchmark::DoNotOptimize(ig.gains(f.views, f.intrinsics, 1)); });
  const auto [ours36_2t, ours36_2t_cpu] = medianMs(reps, [&] { benchmark::DoNotOptimize(ig.gains(f.views, f.intrinsics, 2)); });
  const auto [prep, prep_cpu] = medianMs(reps, [&] {
    core::RearSideInformationGain p(f.volume, f.rough);
    benchmark::DoNotOptimize(p.countableVoxels());
  });
  const auto [ref1, ref1_cpu] = medianMs(reps, [&] { benchmark::DoNotOptimize(referenceRearSideIg(f.volume, f.rough, one[0], f.intrinsics)); });
  const auto [ref36, ref36_cpu] = medianMs(5, [&] {
    for (const auto& v : f.views) benchmark::DoNotOptimize(referenceRearSideIg(f.volume, f.rough, v, f.intrinsics));
  });
  (void)ours36_2t_cpu;
  std::printf("  per view (view 0):   ours %.4f ms (CPU %.4f), reference %.3f ms (CPU %.3f) -> %.0fx\n",
              ours1, ours1_cpu, ref1, ref1_cpu, ref1_cpu / std::max(ours1_cpu, 1e-9));
  std::printf("  per %zu views:        ours %.3f ms (CPU %.3f), reference %.2f ms (CPU %.2f) -> %.0fx\n",
              f.views.size(), ours36, ours36_cpu, ref36, ref36_cpu, ref36_cpu / std::max(ours36_cpu, 1e-9));
  std::printf("  mean per view:       ours %.4f ms, reference %.3f ms (CPU)\n",
              ours36_cpu / static_cast<double>(f.views.size()), ref36_cpu / static_cast<double>(f.views.size()));
  std::printf("  %zu views, 2 threads: %.3f ms wall; preparation (voxel classes) %.3f ms; "
              "prepare + %zu views single thread %.3f ms\n",
              f.views.size(), ours36_2t, prep, f.views.size(), prep_cpu + ours36_cpu);
}

}  // namespace apm::bench
