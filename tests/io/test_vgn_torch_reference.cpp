// The C++ forward pass against PyTorch's own: scripts/vgn/make_reference.py builds VGN's ConvNet
// (scripts/vgn/vgn_net.py) with seeded random weights, saves the state dict as VGN does, converts
// it with convert_weights.py, and saves torch's outputs on a seeded TSDF-like grid; here the
// converted file goes through our loader into VgnNetwork. Needs python3 with torch and numpy
// (scripts/setup-deps installs Debian's python3-torch); APM_PYTHON overrides the interpreter.
// The post-processing is checked the same way against SciPy's filters (python3-scipy).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>

#include "apm/io/npy.hpp"
#include "apm/core/vgn_postprocess.hpp"
#include "apm/io/vgn_weights.hpp"
#include "../support/python_reference.hpp"

namespace {

namespace fs = std::filesystem;

// The bound for "equals PyTorch": float32 sums in another order (torch's oneDNN/ATen
// kernels vs our folded im2col GEMM) differ by a few 1e-6 on outputs of order one.
constexpr float kTorchTolerance = 1e-4f;

class VgnTorchReference : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("apm_vgn_torch_ref_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    status_ = apm::test::makeVgnReference(dir_, 12);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_EQ(status_, 0) << "make_reference.py failed (python3-torch installed? scripts/setup-deps):\n"
                          << apm::io::readFileBytes((dir_ / "log.txt").string());
  }
  static std::vector<float> load(const std::string& name, const std::vector<std::size_t>& shape) {
    apm::io::NpyArray a = apm::io::readNpy((dir_ / (name + ".npy")).string());
    EXPECT_EQ(a.shape, shape) << name;
    return a.data;
  }

  static inline fs::path dir_;
  static inline int status_ = -1;
};

float maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST_F(VgnTorchReference, ForwardPassEqualsTorchForEachKernelAndThreadCount) {
  const apm::core::VgnWeights weights = apm::io::readVgnWeights((dir_ / "weights.vgnw").string());
  const std::vector<float> grid = load("grid", {1, 40, 40, 40});
  const std::vector<float> quality = load("quality", {1, 40, 40, 40});
  const std::vector<float> rotation = load("rotation", {4, 40, 40, 40});
  const std::vector<float> width = load("width", {1, 40, 40, 40});
  using apm::core::VgnGemmKernel;
  for (const VgnGemmKernel kernel : {VgnGemmKernel::Avx512, VgnGemmKernel::Avx2, VgnGemmKernel::Eigen})
  for (const int threads : {1, 2}) {
    if (!apm::core::vgnGemmKernelSupported(kernel)) continue;
    const apm::core::VgnNetwork net(weights, {threads, kernel});
    const apm::core::VgnOutput out = net.forward(grid);
    const float dq = maxAbsDiff(out.quality, quality), dr = maxAbsDiff(out.rotation, rotation),
                dw = maxAbsDiff(out.width, width);
    std::cout << apm::core::vgnGemmKernelName(net.gemmKernel()) << ", threads " << threads
              << ": max |C++ - torch| quality " << dq << ", rotation " << dr << ", width " << dw << "\n";
    EXPECT_LT(dq, kTorchTolerance);
    EXPECT_LT(dr, kTorchTolerance);
    EXPECT_LT(dw, kTorchTolerance);
  }
  // The reference is not degenerate: quality and width vary across the grid.
  const auto [qmin, qmax] = std::minmax_element(quality.begin(), quality.end());
  const auto [wmin, wmax] = std::minmax_element(width.begin(), width.end());
  EXPECT_GT(*qmax - *qmin, 0.1f);
  EXPECT_GT(*wmax - *wmin, 0.5f);
}

// The processed quality goes through three float32 filter passes (SciPy sums in double too).
constexpr float kPostprocessTolerance = 1e-6f;

TEST_F(VgnTorchReference, PostprocessingEqualsScipy) {
  ASSERT_TRUE(fs::exists(dir_ / "pp_quality.npy")) << "no SciPy reference (python3-scipy installed?)";
  const std::vector<float> grid = load("grid", {1, 40, 40, 40});
  const apm::core::VgnOutput out{load("quality", {1, 40, 40, 40}), load("rotation", {4, 40, 40, 40}),
                                 load("pp_width", {40, 40, 40})};
  apm::core::VgnPostprocessConfig config;
  config.quality_threshold = load("pp_threshold", {1})[0];
  const std::vector<float> processed = apm::core::vgnProcessQuality(grid, out, config);
  EXPECT_LT(maxAbsDiff(processed, load("pp_quality", {40, 40, 40})), kPostprocessTolerance);
  const std::vector<apm::core::VgnVoxelGrasp> grasps = apm::core::vgnSelectGrasps(processed, out, config);
  const apm::io::NpyArray expected = apm::io::readNpy((dir_ / "pp_grasps.npy").string());
  ASSERT_EQ(expected.shape.size(), 2u);
  ASSERT_EQ(grasps.size(), expected.shape[0]);
  EXPECT_GT(grasps.size(), 3u);
  for (std::size_t n = 0; n < grasps.size(); ++n)
    EXPECT_EQ(grasps[n].voxel, Eigen::Vector3f(expected.data[3 * n], expected.data[3 * n + 1],
                                               expected.data[3 * n + 2]).cast<int>()) << n;
}

}  // namespace
