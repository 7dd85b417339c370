#pragma once
// VGN's grasp network (Breyer et al., "Volumetric Grasping Network", 2020; their `ConvNet` in
// vgn/networks.py), forward pass only, on the CPU (Eigen, AVX2/AVX-512 kernels, or OpenBLAS).
//
// Input: one grid of 40^3 float, C order [x][y][z], in VGN's convention ((tsdf + 1) / 2, 0 where
// unobserved or |tsdf| >= 0.98; see vgn_grid.hpp). Every convolution is 3D, odd kernel k,
// padding k / 2 (zeros), bias on; "up" is nearest-neighbour upsampling x2 (F.interpolate).
//
//   layer (state-dict key)  kernel stride  channels  grid      activation  parameters  MACs
//   encoder.conv1           5      2       1 -> 16   40 -> 20  relu             2 016   16.0 M
//   encoder.conv2           3      2      16 -> 32   20 -> 10  relu            13 856   13.8 M
//   encoder.conv3           3      2      32 -> 64   10 -> 5   relu            55 360    6.9 M
//   decoder.conv1           3      1      64 -> 64    5        relu           110 656   13.8 M
//   up                                               5 -> 10
//   decoder.conv2           3      1      64 -> 32   10        relu            55 328   55.3 M
//   up                                              10 -> 20
//   decoder.conv3           5      1      32 -> 16   20        relu            64 016  512.0 M
//   up                                              20 -> 40
//   conv_qual               5      1      16 -> 1    40        sigmoid          2 001  128.0 M
//   conv_rot                5      1      16 -> 4    40        L2-normalise     8 004  512.0 M
//   conv_width              5      1      16 -> 1    40        none             2 001  128.0 M
//   total                                                                     313 238  1.386 G
// (weights are (out, in, k, k, k) with the kernel axes in grid order x, y, z; biases (out).)
//
// How it is computed: a convolution on a nearest-upsampled grid equals, for each of the 8 parities
// of the fine output voxel, a 3x3x3 convolution on the coarse grid whose taps are sums of the
// original taps (along an axis, fine taps k = -2..2 at parity s land on coarse offset
// floor((s + k) / 2)). The three upsampled convolutions therefore run on the coarse grid with 8x
// the output channels, then interleave ("depth to space"): 382 M MACs instead of 1.386 G, the
// same function up to float rounding. Each convolution is an im2col + matrix product over
// fixed chunks of output voxels; threads take whole chunks, so the result is bit-identical for
// every thread count.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace apm::core {

inline constexpr int kVgnResolution = 40;
inline constexpr std::size_t kVgnVoxelCount = 40 * 40 * 40;

// One Conv3d's parameters in PyTorch's layout: weight (out, in, k, k, k) C order, bias (out).
struct VgnConvWeights {
  std::vector<float> weight;
  std::vector<float> bias;
};

// All of ConvNet's parameters, one member per state-dict prefix.
struct VgnWeights {
  VgnConvWeights encoder1, encoder2, encoder3;
  VgnConvWeights decoder1, decoder2, decoder3;
  VgnConvWeights quality, rotation, width;

  // Empty when every tensor has its expected size and finite values, else what is wrong (key named).
  [[nodiscard]] std::string validate() const;
};

// The architecture, layer by layer in forward order: the table above.
struct VgnLayerSpec {
  const char* key;  // state-dict prefix; tensors are key + ".weight" and key + ".bias"
  int in_channels;
  int out_channels;
  int kernel;
  int stride;
  VgnConvWeights VgnWeights::*member;

  [[nodiscard]] std::vector<std::size_t> weightShape() const;  // (out, in, k, k, k)
  [[nodiscard]] std::size_t weightCount() const;
};
[[nodiscard]] const std::array<VgnLayerSpec, 9>& vgnLayers();
[[nodiscard]] std::size_t vgnParameterCount();  // 313 238

// The per-voxel outputs, each C order [x][y][z] over 40^3 (rotation: [component][x][y][z],
// components (x, y, z, w) as VGN's scipy quaternions).
struct VgnOutput {
  std::vector<float> quality;   // sigmoid, in (0, 1)
  std::vector<float> rotation;  // unit quaternion per voxel (PyTorch's normalise: / max(|q|, 1e-12))
  std::vector<float> width;     // gripper opening in voxels (unbounded regression)
};

// The matrix-product kernel of the convolutions: Eigen's product, our AVX2+FMA and AVX-512
// kernels, or OpenBLAS's sgemm (Blas: when the build found Debian's OpenMP build of OpenBLAS, and
// that build is the one loaded). Best: AVX-512, else AVX2+FMA, else Eigen; never Blas, which is
// slower on one thread (docs/vgn_detector.md, "Benchmarks"). Different kernels agree within float
// rounding, not bit for bit.
enum class VgnGemmKernel { Best, Eigen, Avx2, Avx512, Blas };
[[nodiscard]] const char* vgnGemmKernelName(VgnGemmKernel kernel);  // "best", "eigen", "avx2", ...
[[nodiscard]] bool vgnGemmKernelSupported(VgnGemmKernel kernel);    // by this CPU and build

struct VgnNetworkConfig {
  int num_threads = 1;  // threads per forward pass; 1 = none spawned. Any count gives the same bits.
  VgnGemmKernel kernel = VgnGemmKernel::Best;  // one this CPU or build lacks is refused
  [[nodiscard]] std::string validate() const;  // empty when usable, else the field named
};

class VgnNetwork {
 public:
  using Config = VgnNetworkConfig;

  // Throws std::invalid_argument when weights.validate() or config.validate() fails.
  explicit VgnNetwork(const VgnWeights& weights, const Config& config = Config{});

  // grid: kVgnVoxelCount values (else std::invalid_argument). Thread-safe (const, no shared state).
  [[nodiscard]] VgnOutput forward(const std::vector<float>& grid) const;

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] VgnGemmKernel gemmKernel() const { return kernel_; }  // the one in use (never Best)

  // A convolution ready to run: taps x in_channels x out_channels weights, tap-major.
  struct PackedConv {
    int in_channels = 0;
    int out_channels = 0;
    int kernel = 0;
    int stride = 1;
    std::vector<float> weight;  // ((tap * in) + c) * out + n
    std::vector<float> bias;    // out
  };

 private:
  Config config_;
  VgnGemmKernel kernel_ = VgnGemmKernel::Eigen;
  PackedConv encoder1_, encoder2_, encoder3_, decoder1_;
  PackedConv decoder2_folded_, decoder3_folded_, heads_folded_;  // on the coarse grid, 8x outputs
};

}  // namespace apm::core
