// VGN's network: one forward pass on a 40^3 grid (seeded random weights; the cost does not depend
// on their values), on 1 and 2 threads, with the CPU's SIMD kernel and with Eigen's product; the
// post-processing; one whole detection.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "apm/core/vgn_network.hpp"
#include "apm/core/vgn_postprocess.hpp"

namespace {

apm::core::VgnWeights seededWeights(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.05f);
  apm::core::VgnWeights w;
  for (const auto& layer : apm::core::vgnLayers()) {
    auto& c = w.*layer.member;
    c.weight.resize(layer.weightCount());
    c.bias.resize(static_cast<std::size_t>(layer.out_channels));
    for (float& v : c.weight) v = n(rng);
    for (float& v : c.bias) v = n(rng);
  }
  return w;
}

std::vector<float> seededGrid(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> g(apm::core::kVgnVoxelCount);
  for (float& v : g) v = u(rng) < 0.7f ? 0.0f : u(rng);
  return g;
}

// Arguments: threads, and the kernel (0 best, 1 Eigen, 2 AVX2, 3 AVX-512).
void BM_VgnForward(benchmark::State& state) {
  const auto kernel = static_cast<apm::core::VgnGemmKernel>(state.range(1));
  if (!apm::core::vgnGemmKernelSupported(kernel)) {
    state.SkipWithError("kernel not supported by this CPU");
    return;
  }
  const apm::core::VgnNetwork net(seededWeights(1), {static_cast<int>(state.range(0)), kernel});
  state.SetLabel(apm::core::vgnGemmKernelName(net.gemmKernel()));
  const std::vector<float> grid = seededGrid(2);
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(grid));
  // 382 M multiply-adds per pass as computed (1.386 G in the unfolded architecture).
  state.counters["GMAC/s"] = benchmark::Counter(0.382e9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_VgnForward)->ArgNames({"threads", "kernel"})->ArgsProduct({{1, 2}, {3, 2, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime();

// VGN's post-processing alone (smoothing, surface band, width, threshold, NMS), single-threaded.
void BM_VgnPostprocess(benchmark::State& state) {
  const apm::core::VgnNetwork net(seededWeights(1));
  const std::vector<float> grid = seededGrid(2);
  const apm::core::VgnOutput out = net.forward(grid);
  apm::core::VgnPostprocessConfig config;
  config.quality_threshold = 0.5;  // random weights: let some voxels through to the NMS
  config.min_width_voxels = -1e9;
  for (auto _ : state) benchmark::DoNotOptimize(apm::core::vgnDetectGrasps(grid, out, config));
}
BENCHMARK(BM_VgnPostprocess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// One detection: forward pass + post-processing.
void BM_VgnDetection(benchmark::State& state) {
  const apm::core::VgnNetwork net(seededWeights(1), {static_cast<int>(state.range(0))});
  state.SetLabel(apm::core::vgnGemmKernelName(net.gemmKernel()));
  const std::vector<float> grid = seededGrid(2);
  for (auto _ : state) benchmark::DoNotOptimize(apm::core::vgnDetectGrasps(grid, net.forward(grid)));
}
BENCHMARK(BM_VgnDetection)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
