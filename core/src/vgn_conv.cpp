#include "vgn_conv.hpp"

#include <algorithm>
#include <cstddef>
#include <thread>

#include <Eigen/Core>

namespace apm::core::vgn {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Output voxels per GEMM: small enough for the im2col block to stay in L2 (64 x 432 floats for
// the heads), large enough for Eigen's blocking to pay off.
constexpr int kChunkVoxels = 64;

std::size_t weightIndex(const VgnLayerSpec& s, int n, int c, int kx, int ky, int kz) {
  const auto k = static_cast<std::size_t>(s.kernel);
  return ((((static_cast<std::size_t>(n) * s.in_channels + c) * k + kx) * k + ky) * k + kz);
}

int outputSize(const PackedConv& conv, int in_size) {
  return (in_size + 2 * (conv.kernel / 2) - conv.kernel) / conv.stride + 1;
}

// im2col rows for output voxels [first, first + rows): row r holds taps x in_channels inputs.
void gatherColumns(const PackedConv& conv, const Volume& in, int out_size, int first, int rows,
                   float* col) {
  const int k = conv.kernel, pad = k / 2, c_in = in.channels;
  const std::size_t row_len = static_cast<std::size_t>(k) * k * k * c_in;
  for (int r = 0; r < rows; ++r) {
    const int v = first + r;
    const int ox = v / (out_size * out_size), oy = (v / out_size) % out_size, oz = v % out_size;
    float* dst = col + static_cast<std::size_t>(r) * row_len;
    for (int kx = 0; kx < k; ++kx) {
      const int ix = ox * conv.stride + kx - pad;
      for (int ky = 0; ky < k; ++ky) {
        const int iy = oy * conv.stride + ky - pad;
        for (int kz = 0; kz < k; ++kz, dst += c_in) {
          const int iz = oz * conv.stride + kz - pad;
          if (ix < 0 || iy < 0 || iz < 0 || ix >= in.size || iy >= in.size || iz >= in.size) {
            std::fill(dst, dst + c_in, 0.0f);
            continue;
          }
          const float* src =
              in.data.data() + ((static_cast<std::size_t>(ix) * in.size + iy) * in.size + iz) * c_in;
          std::copy(src, src + c_in, dst);
        }
      }
    }
  }
}

void convolveChunk(const PackedConv& conv, const Volume& in, int out_size, int first, int rows,
                   bool relu, GemmKernel kernel, std::vector<float>& col, Volume& out) {
  const int taps_in = conv.kernel * conv.kernel * conv.kernel * conv.in_channels;
  col.resize(static_cast<std::size_t>(rows) * taps_in);
  gatherColumns(conv, in, out_size, first, rows, col.data());
  float* y_data = out.data.data() + static_cast<std::size_t>(first) * conv.out_channels;
  gemm(kernel, col.data(), conv.weight.data(), y_data, rows, taps_in, conv.out_channels);
  const Eigen::Map<const Eigen::RowVectorXf> bias(conv.bias.data(), conv.out_channels);
  Eigen::Map<RowMatrix> y(y_data, rows, conv.out_channels);
  y.rowwise() += bias;
  if (relu) y = y.cwiseMax(0.0f);
}

}  // namespace

PackedConv pack(const VgnConvWeights& weights, const VgnLayerSpec& spec) {
  PackedConv p{spec.in_channels, spec.out_channels, spec.kernel, spec.stride, {}, weights.bias};
  const int k = spec.kernel;
  p.weight.resize(spec.weightCount());
  std::size_t i = 0;
  for (int kx = 0; kx < k; ++kx)
    for (int ky = 0; ky < k; ++ky)
      for (int kz = 0; kz < k; ++kz)
        for (int c = 0; c < spec.in_channels; ++c)
          for (int n = 0; n < spec.out_channels; ++n)
            p.weight[i++] = weights.weight[weightIndex(spec, n, c, kx, ky, kz)];
  return p;
}

PackedConv foldUpsampled(const VgnConvWeights& weights, const VgnLayerSpec& spec) {
  const int k = spec.kernel, pad = k / 2, c_in = spec.in_channels, n_out = spec.out_channels;
  PackedConv p{c_in, 8 * n_out, 3, 1, {}, {}};
  std::vector<double> sum(static_cast<std::size_t>(27) * c_in * 8 * n_out, 0.0);
  // Fine tap kk at parity s reads coarse offset floor((s + kk - pad) / 2) in -1..1; as a tap index
  // that is the offset + 1 (the sum stays >= -2, so integer division floors).
  const auto coarseTap = [pad](int s, int kk) { return (s + kk - pad + 2) / 2; };
  for (int parity = 0; parity < 8; ++parity) {
    const int sx = parity >> 2, sy = (parity >> 1) & 1, sz = parity & 1;
    for (int kx = 0; kx < k; ++kx)
      for (int ky = 0; ky < k; ++ky)
        for (int kz = 0; kz < k; ++kz) {
          const int tap = (coarseTap(sx, kx) * 3 + coarseTap(sy, ky)) * 3 + coarseTap(sz, kz);
          for (int c = 0; c < c_in; ++c)
            for (int n = 0; n < n_out; ++n)
              sum[(static_cast<std::size_t>(tap) * c_in + c) * p.out_channels + parity * n_out + n] +=
                  weights.weight[weightIndex(spec, n, c, kx, ky, kz)];
        }
    p.bias.insert(p.bias.end(), weights.bias.begin(), weights.bias.end());
  }
  p.weight.resize(sum.size());
  std::transform(sum.begin(), sum.end(), p.weight.begin(),
                 [](double v) { return static_cast<float>(v); });
  return p;
}

Volume convolve(const PackedConv& conv, const Volume& in, bool relu, int num_threads,
                GemmKernel kernel) {
  const int out_size = outputSize(conv, in.size);
  const int voxels = out_size * out_size * out_size;
  Volume out{out_size, conv.out_channels,
             std::vector<float>(static_cast<std::size_t>(voxels) * conv.out_channels)};
  const int chunks = (voxels + kChunkVoxels - 1) / kChunkVoxels;
  const auto work = [&](int thread, int stride) {
    std::vector<float> col;
    for (int c = thread; c < chunks; c += stride) {
      const int first = c * kChunkVoxels;
      convolveChunk(conv, in, out_size, first, std::min(kChunkVoxels, voxels - first), relu, kernel,
                    col, out);
    }
  };
  const int threads = std::max(1, std::min(num_threads, chunks));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t, threads);
  work(0, threads);
  for (auto& t : pool) t.join();
  return out;
}

Volume depthToSpace(const Volume& coarse) {
  const int n = coarse.channels / 8, s = coarse.size, f = 2 * s;
  Volume fine{f, n, std::vector<float>(static_cast<std::size_t>(f) * f * f * n)};
  for (int x = 0; x < f; ++x)
    for (int y = 0; y < f; ++y)
      for (int z = 0; z < f; ++z) {
        const int parity = ((x & 1) * 2 + (y & 1)) * 2 + (z & 1);
        const float* src = coarse.data.data() +
                           ((static_cast<std::size_t>(x / 2) * s + y / 2) * s + z / 2) * coarse.channels +
                           parity * n;
        std::copy(src, src + n, fine.data.data() + ((static_cast<std::size_t>(x) * f + y) * f + z) * n);
      }
  return fine;
}

}  // namespace apm::core::vgn
