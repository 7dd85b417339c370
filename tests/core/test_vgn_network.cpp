// VgnNetwork (folded, im2col + GEMM) against a naive 7-loop forward pass of VGN's ConvNet written
// straight from the layer table: explicit nearest upsampling, zero padding by bounds checks,
// double accumulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "apm/core/vgn_network.hpp"

namespace {

using apm::core::kVgnVoxelCount;
using apm::core::VgnConvWeights;
using apm::core::VgnLayerSpec;
using apm::core::VgnNetwork;
using apm::core::VgnOutput;
using apm::core::VgnWeights;

// Float sums of up to 1728 products in a different order (and taps pre-summed by the folding)
// against double sums: a few 1e-6 on outputs of order one.
constexpr float kForwardTolerance = 1e-4f;

// Channels-first volume (c, x, y, z).
struct Tensor {
  int channels = 0;
  int size = 0;
  std::vector<double> v;
  double& at(int c, int x, int y, int z) { return v[((std::size_t(c) * size + x) * size + y) * size + z]; }
  double at(int c, int x, int y, int z) const {
    return v[((std::size_t(c) * size + x) * size + y) * size + z];
  }
};

Tensor naiveConv(const Tensor& in, const VgnConvWeights& w, const VgnLayerSpec& s) {
  const int k = s.kernel, pad = k / 2, out_size = (in.size + 2 * pad - k) / s.stride + 1;
  Tensor out{s.out_channels, out_size, std::vector<double>(std::size_t(s.out_channels) * out_size * out_size * out_size)};
  for (int n = 0; n < s.out_channels; ++n)
    for (int ox = 0; ox < out_size; ++ox)
      for (int oy = 0; oy < out_size; ++oy)
        for (int oz = 0; oz < out_size; ++oz) {
          double acc = w.bias[n];
          for (int c = 0; c < s.in_channels; ++c)
            for (int kx = 0; kx < k; ++kx)
              for (int ky = 0; ky < k; ++ky)
                for (int kz = 0; kz < k; ++kz) {
                  const int ix = ox * s.stride + kx - pad, iy = oy * s.stride + ky - pad,
                            iz = oz * s.stride + kz - pad;
                  if (ix < 0 || iy < 0 || iz < 0 || ix >= in.size || iy >= in.size || iz >= in.size) continue;
                  acc += w.weight[((((std::size_t(n) * s.in_channels + c) * k + kx) * k + ky) * k + kz)] *
                         in.at(c, ix, iy, iz);
                }
          out.at(n, ox, oy, oz) = acc;
        }
  return out;
}

Tensor relu(Tensor t) {
  for (double& x : t.v) x = std::max(x, 0.0);
  return t;
}

Tensor upsample(const Tensor& in) {
  Tensor out{in.channels, 2 * in.size, std::vector<double>(in.v.size() * 8)};
  for (int c = 0; c < in.channels; ++c)
    for (int x = 0; x < out.size; ++x)
      for (int y = 0; y < out.size; ++y)
        for (int z = 0; z < out.size; ++z) out.at(c, x, y, z) = in.at(c, x / 2, y / 2, z / 2);
  return out;
}

VgnOutput naiveForward(const VgnWeights& w, const std::vector<float>& grid) {
  const auto& l = apm::core::vgnLayers();
  Tensor x{1, 40, std::vector<double>(grid.begin(), grid.end())};
  for (int i = 0; i < 4; ++i) x = relu(naiveConv(x, w.*l[i].member, l[i]));
  x = relu(naiveConv(upsample(x), w.decoder2, l[4]));
  x = relu(naiveConv(upsample(x), w.decoder3, l[5]));
  x = upsample(x);
  const Tensor q = naiveConv(x, w.quality, l[6]), r = naiveConv(x, w.rotation, l[7]),
               wd = naiveConv(x, w.width, l[8]);
  VgnOutput out;
  for (std::size_t v = 0; v < kVgnVoxelCount; ++v) {
    out.quality.push_back(float(1.0 / (1.0 + std::exp(-q.v[v]))));
    out.width.push_back(float(wd.v[v]));
  }
  out.rotation.resize(4 * kVgnVoxelCount);
  for (std::size_t v = 0; v < kVgnVoxelCount; ++v) {
    double norm = 0;
    for (std::size_t c = 0; c < 4; ++c) norm += r.v[c * kVgnVoxelCount + v] * r.v[c * kVgnVoxelCount + v];
    for (std::size_t c = 0; c < 4; ++c)
      out.rotation[c * kVgnVoxelCount + v] = float(r.v[c * kVgnVoxelCount + v] / std::max(std::sqrt(norm), 1e-12));
  }
  return out;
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

// Values in [0, 1] with a third of the voxels 0, like an observed band in VGN's grid.
std::vector<float> randomGrid(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> g(kVgnVoxelCount);
  for (float& v : g) v = u(rng) < 0.33f ? 0.0f : u(rng);
  return g;
}

float maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(VgnNetwork, ArchitectureHasVgnsParameterCount) {
  EXPECT_EQ(apm::core::vgnParameterCount(), 313238u);
}

// Every kernel: the hand-written AVX-512 and AVX2 ones (skipped on a CPU without them), OpenBLAS's
// sgemm (skipped when not built in) and Eigen's portable product.
using apm::core::VgnGemmKernel;
class VgnNetworkKernels : public ::testing::TestWithParam<VgnGemmKernel> {
 protected:
  void SetUp() override {
    if (!apm::core::vgnGemmKernelSupported(GetParam()))
      GTEST_SKIP() << apm::core::vgnGemmKernelName(GetParam()) << " not supported by this CPU or build";
  }
};

TEST_P(VgnNetworkKernels, ForwardEqualsNaiveReference) {
  const VgnWeights w = randomWeights(3);
  const std::vector<float> grid = randomGrid(4);
  const VgnNetwork net(w, {1, GetParam()});
  std::cout << "kernel " << apm::core::vgnGemmKernelName(net.gemmKernel()) << "\n";
  const VgnOutput fast = net.forward(grid);
  const VgnOutput ref = naiveForward(w, grid);
  EXPECT_LT(maxAbsDiff(fast.quality, ref.quality), kForwardTolerance);
  EXPECT_LT(maxAbsDiff(fast.rotation, ref.rotation), kForwardTolerance);
  EXPECT_LT(maxAbsDiff(fast.width, ref.width), kForwardTolerance);
  // The outputs are not flat (a broken layer feeding a constant would pass a loose check).
  const auto [qmin, qmax] = std::minmax_element(ref.quality.begin(), ref.quality.end());
  EXPECT_GT(*qmax - *qmin, 0.1f);
}

TEST_P(VgnNetworkKernels, SameBitsForEveryThreadCount) {
  const VgnWeights w = randomWeights(5);
  const std::vector<float> grid = randomGrid(6);
  const VgnOutput one = VgnNetwork(w, {1, GetParam()}).forward(grid);
  for (const int threads : {1, 2, 3}) {
    const VgnOutput many = VgnNetwork(w, {threads, GetParam()}).forward(grid);
    EXPECT_EQ(one.quality, many.quality) << threads;
    EXPECT_EQ(one.rotation, many.rotation) << threads;
    EXPECT_EQ(one.width, many.width) << threads;
  }
}

std::string kernelTestName(const ::testing::TestParamInfo<VgnGemmKernel>& param_info) {
  return apm::core::vgnGemmKernelName(param_info.param);
}
INSTANTIATE_TEST_SUITE_P(Kernels, VgnNetworkKernels,
                         ::testing::Values(VgnGemmKernel::Blas, VgnGemmKernel::Avx512, VgnGemmKernel::Avx2,
                                           VgnGemmKernel::Eigen),
                         kernelTestName);

TEST(VgnNetwork, BestKernelResolvesToASupportedOne) {
  const VgnGemmKernel k = VgnNetwork(randomWeights(1)).gemmKernel();
  EXPECT_NE(k, VgnGemmKernel::Best);
  EXPECT_TRUE(apm::core::vgnGemmKernelSupported(k));
  EXPECT_EQ(VgnNetwork(randomWeights(1), {1, VgnGemmKernel::Eigen}).gemmKernel(), VgnGemmKernel::Eigen);
}

TEST(VgnNetwork, RejectsBadWeightsGridAndConfigNamingTheField) {
  VgnWeights w = randomWeights(7);
  w.decoder2.bias.pop_back();
  try {
    VgnNetwork net(w);
    FAIL() << "accepted a short bias";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("decoder.conv2.bias"), std::string::npos) << e.what();
  }
  w = randomWeights(7);
  w.rotation.weight[10] = std::nanf("");
  EXPECT_THROW(VgnNetwork{w}, std::invalid_argument);
  w = randomWeights(7);
  EXPECT_THROW(VgnNetwork(w, {0}), std::invalid_argument);
  const VgnNetwork net(w);
  EXPECT_THROW((void)net.forward(std::vector<float>(100)), std::invalid_argument);
}

}  // namespace
