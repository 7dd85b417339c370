#pragma once
// The convolution kernels behind VgnNetwork (private to core/src): packing PyTorch's Conv3d
// weights, folding an "upsample x2 then convolve" pair into one coarse-grid convolution, the
// convolution itself (im2col + GEMM, channels-last activations) and depth-to-space.
#include <vector>

#include "apm/core/vgn_network.hpp"
#include "vgn_gemm.hpp"

namespace apm::core::vgn {

using PackedConv = VgnNetwork::PackedConv;

// Channels-last volume: value (x, y, z, c) at ((x * size + y) * size + z) * channels + c.
struct Volume {
  int size = 0;
  int channels = 0;
  std::vector<float> data;
};

// PyTorch (out, in, k, k, k) -> tap-major packing; the layer's own kernel and stride.
[[nodiscard]] PackedConv pack(const VgnConvWeights& weights, const VgnLayerSpec& spec);

// A stride-1 convolution applied to a nearest-upsampled (x2) input, rewritten as a 3x3x3
// convolution on the coarse input with 8 * out channels, channel (parity * out + n), parity =
// (sx * 2 + sy) * 2 + sz for the fine voxel (2 mx + sx, 2 my + sy, 2 mz + sz). Taps are summed in
// double. Kernels up to 5 (coarse offsets stay in -1..1).
[[nodiscard]] PackedConv foldUpsampled(const VgnConvWeights& weights, const VgnLayerSpec& spec);

// out = conv(in) + bias, then relu if asked; zero padding kernel / 2. Output voxels are computed
// in fixed chunks; threads take whole chunks, so any thread count gives the same bits.
[[nodiscard]] Volume convolve(const PackedConv& conv, const Volume& in, bool relu, int num_threads,
                              GemmKernel kernel);

// Coarse (size, 8 * c) -> fine (2 * size, c), the inverse of the parity channel split above.
[[nodiscard]] Volume depthToSpace(const Volume& coarse);

}  // namespace apm::core::vgn
