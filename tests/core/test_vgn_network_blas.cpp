// The Blas kernel (OpenBLAS's sgemm) against our own: on every GEMM shape the network runs, and on
// a whole forward pass over the grid of a rendered scene; and the properties the episodes rely on:
// it starts no thread, and concurrent passes give the bits of a lone one. Skipped when this build
// or the loaded OpenBLAS lacks it (core/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "../../core/src/vgn_gemm.hpp"  // the GEMM alone, on the network's own shapes
#include "analytic_depth.hpp"
#include "apm/core/vgn_grid.hpp"
#include "apm/core/vgn_network.hpp"

namespace {

using apm::core::VgnConvWeights;
using apm::core::VgnGemmKernel;
using apm::core::VgnNetwork;
using apm::core::VgnOutput;
using apm::core::VgnWeights;

// One GEMM output, Blas against ours, relative to the sum of its |products|: both are float sums
// of the same products in different orders (OpenBLAS blocks depth, ours runs it in order), each
// off the exact sum by about sqrt(depth) roundings of 2^-24 of that scale for products of random
// sign (2.5e-6 at depth 1728; the worst-case bound, depth * 2^-24 = 1e-4, assumes every rounding
// goes one way). A wrong tap or a dropped product, of order 1 / depth of the scale, shows.
constexpr double kBlasVsOursTolerance = 1e-5;

// One network output, Blas against ours: the per-layer differences above, carried through seven
// layers of outputs of order one, as kForwardTolerance in test_vgn_network.cpp.
constexpr float kBlasForwardTolerance = 1e-4f;

VgnGemmKernel ourKernel() {
  for (const VgnGemmKernel k : {VgnGemmKernel::Avx512, VgnGemmKernel::Avx2})
    if (apm::core::vgnGemmKernelSupported(k)) return k;
  return VgnGemmKernel::Eigen;
}

class VgnBlas : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!apm::core::vgnGemmKernelSupported(VgnGemmKernel::Blas))
      GTEST_SKIP() << "no Blas kernel (built without OpenBLAS's OpenMP build, or another one loaded)";
  }
};

// The GEMMs of VgnNetwork::forward, derived from the layer table as the network packs it: depth
// taps x inputs, n outputs; the upsampled convolutions folded (27 taps, 8 x the outputs), the three
// heads as one 6-channel convolution.
struct GemmShape {
  const char* layer;
  int depth;
  int n;
};

std::vector<GemmShape> networkGemmShapes() {
  const auto& l = apm::core::vgnLayers();
  std::vector<GemmShape> shapes;
  for (int i = 0; i < 4; ++i)
    shapes.push_back({l[i].key, l[i].kernel * l[i].kernel * l[i].kernel * l[i].in_channels, l[i].out_channels});
  for (int i : {4, 5}) shapes.push_back({l[i].key, 27 * l[i].in_channels, 8 * l[i].out_channels});
  shapes.push_back({"heads", 27 * l[6].in_channels, 8 * (l[6].out_channels + l[7].out_channels + l[8].out_channels)});
  return shapes;
}

// Post-ReLU activations (a third zero) and He-normal weights, as in the network.
void randomOperands(int rows, int depth, int n, unsigned seed, std::vector<float>& a, std::vector<float>& w) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> g(0.0f, float(std::sqrt(2.0 / depth)));
  a.resize(std::size_t(rows) * depth);
  w.resize(std::size_t(depth) * n);
  for (float& v : a) v = u(rng) < 0.33f ? 0.0f : u(rng);
  for (float& v : w) v = g(rng);
}

// The largest |Blas - ours| / sum_k |a_rk w_kc| over the outputs of one product.
double largestRelativeDifference(const GemmShape& s, int rows, unsigned seed) {
  std::vector<float> a, w;
  randomOperands(rows, s.depth, s.n, seed, a, w);
  std::vector<float> blas(std::size_t(rows) * s.n), ours(blas.size());
  apm::core::vgn::gemm(VgnGemmKernel::Blas, a.data(), w.data(), blas.data(), rows, s.depth, s.n);
  apm::core::vgn::gemm(ourKernel(), a.data(), w.data(), ours.data(), rows, s.depth, s.n);
  double largest = 0.0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < s.n; ++c) {
      double scale = 0.0;
      for (int k = 0; k < s.depth; ++k)
        scale += std::abs(double(a[std::size_t(r) * s.depth + k]) * w[std::size_t(k) * s.n + c]);
      const std::size_t i = std::size_t(r) * s.n + c;
      largest = std::max(largest, std::abs(double(blas[i]) - ours[i]) / std::max(scale, 1e-30));
    }
  return largest;
}

TEST_F(VgnBlas, EqualsOurKernelOnEveryLayersShape) {
  // Rows: a whole chunk (64 voxels) and the last, partial chunks of the 10^3 and 5^3 grids, and 1.
  double overall = 0.0;
  unsigned seed = 10;
  for (const GemmShape& s : networkGemmShapes())
    for (const int rows : {64, 61, 40, 1}) {
      const double d = largestRelativeDifference(s, rows, seed++);
      EXPECT_LT(d, kBlasVsOursTolerance) << s.layer << ", " << rows << " x " << s.depth << " x " << s.n;
      overall = std::max(overall, d);
    }
  std::cout << "largest |blas - " << apm::core::vgnGemmKernelName(ourKernel())
            << "| / sum |products|: " << overall << "\n";
}

// He-normal weights (activations of order one through all layers), biases uniform +-0.1.
VgnWeights randomWeights(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> bias(-0.1f, 0.1f);
  VgnWeights w;
  for (const auto& layer : apm::core::vgnLayers()) {
    const double fan_in = double(layer.weightCount()) / layer.out_channels;
    std::normal_distribution<float> weight(0.0f, float(std::sqrt(2.0 / fan_in)));
    VgnConvWeights& c = w.*layer.member;
    for (std::size_t i = 0; i < layer.weightCount(); ++i) c.weight.push_back(weight(rng));
    for (int i = 0; i < layer.out_channels; ++i) c.bias.push_back(bias(rng));
  }
  return w;
}

// VGN's grid of a rendered scene: a box and a ball on the floor, seen from three sides (the far
// side unobserved), the TSDF placed as the reference places it.
std::vector<float> sceneGrid() {
  const apm::core::Aabb box{{0.10, 0.12, 0.0}, {0.17, 0.17, 0.10}};
  apm::test::AnalyticScene scene;
  scene.boxes = {box};
  scene.spheres = {{Eigen::Vector3d(0.20, 0.20, 0.03), 0.03}};
  scene.floor = true;
  apm::core::TsdfVolume tsdf({}, apm::core::TsdfVolume::originForTarget(box.center(), 0.0));
  const auto intrinsics = apm::test::intrinsics320();
  for (int view = 0; view < 3; ++view) {
    const double a = 0.3 + view * std::numbers::pi / 3.0;
    const Eigen::Vector3d eye = box.center() + Eigen::Vector3d(0.5 * std::cos(a), 0.5 * std::sin(a), 0.4);
    const Eigen::Isometry3d T_W_C = apm::test::lookAt(eye, box.center());
    tsdf.integrate(scene.render(intrinsics, T_W_C), intrinsics, T_W_C);
  }
  return apm::core::vgnGrid(tsdf);
}

float maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST_F(VgnBlas, ForwardOnASceneGridEqualsOurKernel) {
  const std::vector<float> grid = sceneGrid();
  ASSERT_GT(std::count_if(grid.begin(), grid.end(), [](float v) { return v > 0.0f; }), 1000);
  const VgnWeights w = randomWeights(21);
  const VgnOutput blas = VgnNetwork(w, {1, VgnGemmKernel::Blas}).forward(grid);
  const VgnOutput ours = VgnNetwork(w, {1, ourKernel()}).forward(grid);
  const float dq = maxAbsDiff(blas.quality, ours.quality), dr = maxAbsDiff(blas.rotation, ours.rotation),
              dw = maxAbsDiff(blas.width, ours.width);
  std::cout << "max |blas - " << apm::core::vgnGemmKernelName(ourKernel()) << "|: quality " << dq
            << ", rotation " << dr << ", width " << dw << "\n";
  EXPECT_LT(dq, kBlasForwardTolerance);
  EXPECT_LT(dr, kBlasForwardTolerance);
  EXPECT_LT(dw, kBlasForwardTolerance);
  const auto [wmin, wmax] = std::minmax_element(ours.width.begin(), ours.width.end());
  EXPECT_GT(*wmax - *wmin, 0.1f);  // not a flat output
}

int threadsOfThisProcess() {
  const std::filesystem::path tasks("/proc/self/task");
  return int(std::distance(std::filesystem::directory_iterator(tasks), std::filesystem::directory_iterator{}));
}

// Each episode's pass must stay on its one thread: OpenBLAS (or its OpenMP runtime) starting
// threads of its own would show here, as they stay alive after the call.
TEST_F(VgnBlas, ForwardStartsNoThread) {
  if (!std::filesystem::exists("/proc/self/task")) GTEST_SKIP() << "no /proc/self/task";
  const VgnNetwork net(randomWeights(22), {1, VgnGemmKernel::Blas});
  const int before = threadsOfThisProcess();
  (void)net.forward(sceneGrid());
  EXPECT_EQ(threadsOfThisProcess(), before);
}

// Episodes run their passes at once: a BLAS whose calls share state unlocked gives some wrong
// products then (Debian's serial OpenBLAS, forced in here, failed this in 4 of 6 runs).
TEST_F(VgnBlas, ConcurrentForwardsGiveTheBitsOfALoneOne) {
  const VgnNetwork net(randomWeights(23), {1, VgnGemmKernel::Blas});
  const std::vector<float> grid = sceneGrid();
  const VgnOutput lone = net.forward(grid);
  constexpr int kThreads = 4, kPasses = 8;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      for (int p = 0; p < kPasses; ++p) {
        const VgnOutput out = net.forward(grid);
        mismatches[t] += out.quality != lone.quality || out.rotation != lone.rotation || out.width != lone.width;
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

// Best is the fastest on one thread, measured (docs/vgn_detector.md): ours, not OpenBLAS.
TEST_F(VgnBlas, BestKeepsOurKernel) {
  EXPECT_EQ(VgnNetwork(randomWeights(1)).gemmKernel(), ourKernel());
}

}  // namespace
