// VGN's network: one forward pass on a 40^3 grid (seeded random weights; the cost does not depend
// on their values), on 1 and 2 threads, with each GEMM kernel (OpenBLAS's, our AVX-512 and AVX2
// ones, Eigen's product), and two passes at once as two episodes run them; the post-processing;
// one whole detection; the grasp detector end to end on a box's TSDF.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "apm/core/vgn_grasp_detector.hpp"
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

// Runs forward passes with the given threads and kernel (0 best, 1 Eigen, 2 AVX2, 3 AVX-512,
// 4 OpenBLAS), labelled with the kernel; skipped when this CPU or build lacks it.
void runForward(benchmark::State& state, int threads, std::int64_t kernel_index) {
  const auto kernel = static_cast<apm::core::VgnGemmKernel>(kernel_index);
  if (!apm::core::vgnGemmKernelSupported(kernel)) {
    state.SkipWithError("kernel not supported by this CPU or build");
    return;
  }
  const apm::core::VgnNetwork net(seededWeights(1), {threads, kernel});
  state.SetLabel(apm::core::vgnGemmKernelName(net.gemmKernel()));
  const std::vector<float> grid = seededGrid(2);
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(grid));
  // 382 M multiply-adds per pass as computed (1.386 G in the unfolded architecture).
  state.counters["GMAC/s"] = benchmark::Counter(0.382e9, benchmark::Counter::kIsIterationInvariantRate);
}

// Arguments: threads, and the kernel.
void BM_VgnForward(benchmark::State& state) {
  runForward(state, static_cast<int>(state.range(0)), state.range(1));
}
BENCHMARK(BM_VgnForward)->ArgNames({"threads", "kernel"})->ArgsProduct({{1, 2}, {4, 3, 2, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime();

// Two passes at once, one network thread each, as two episodes run them: whether a kernel keeps its
// speed when every core runs one (a kernel serialised inside, or starting threads, would not).
// GMAC/s is the sum over both.
void BM_VgnForwardConcurrent(benchmark::State& state) { runForward(state, 1, state.range(0)); }
BENCHMARK(BM_VgnForwardConcurrent)->ArgName("kernel")->Arg(4)->Arg(3)->Threads(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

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

// The reference's scene: a 7 x 5 x 10 cm box on the table (z = 0) in the middle of the 30 cm
// cube placed 1 cm above the table; observed within the truncation band of the surface except
// behind the box (x > 0.2 m), as from one side.
apm::core::TsdfVolume boxTsdf() {
  const Eigen::Vector3d centre(0.15, 0.15, 0.05), half(0.035, 0.025, 0.05);
  apm::core::TsdfVolume tsdf({}, apm::core::TsdfVolume::originForTarget(centre, 0.0));
  std::vector<float> value(tsdf.voxelCount()), weight(tsdf.voxelCount());
  const int r = tsdf.resolution();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      for (int k = 0; k < r; ++k) {
        const Eigen::Vector3d p = tsdf.voxelCentre_W(i, j, k);
        const Eigen::Vector3d q = (p - centre).cwiseAbs() - half;
        const double sdf = std::min(p.z(), q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0));
        const std::size_t n = tsdf.index(i, j, k);
        value[n] = static_cast<float>(std::clamp(sdf / tsdf.truncation_m(), -1.0, 1.0));
        weight[n] = sdf > -tsdf.truncation_m() && p.x() <= 0.2 ? 1.0f : 0.0f;
      }
  tsdf.setData(std::move(value), std::move(weight));
  return tsdf;
}

// VgnGraspDetector::detect end to end (grid, forward pass, post-processing, frames, filters) on
// the box's TSDF; random weights at q_th 0.5 so some grasps reach the filters.
void BM_VgnGraspDetector(benchmark::State& state) {
  apm::core::VgnNetwork::Config net_config;
  net_config.num_threads = static_cast<int>(state.range(0));
  const auto net = std::make_shared<const apm::core::VgnNetwork>(seededWeights(1), net_config);
  apm::core::VgnGraspDetector::Config config;
  config.postprocess.quality_threshold = 0.5;
  config.postprocess.min_width_voxels = -1e9;
  const apm::core::VgnGraspDetector detector(net, config);
  const apm::core::TsdfVolume tsdf = boxTsdf();
  const apm::core::Aabb target{{0.095, 0.105, 0.0}, {0.205, 0.195, 0.2}};  // the rough box
  std::size_t grasps = 0;
  for (auto _ : state) {
    const auto g = detector.detect(tsdf, target);
    grasps = g.size();
    benchmark::DoNotOptimize(g);
  }
  state.SetLabel(std::string(apm::core::vgnGemmKernelName(net->gemmKernel())) + ", " +
                 std::to_string(grasps) + " grasps");
}
BENCHMARK(BM_VgnGraspDetector)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
