#include "apm/core/voxel_filters.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace apm::core {

namespace {

void checkSize(std::size_t n, const std::array<int, 3>& d) {
  if (d[0] < 1 || d[1] < 1 || d[2] < 1 ||
      n != static_cast<std::size_t>(d[0]) * static_cast<std::size_t>(d[1]) * static_cast<std::size_t>(d[2]))
    throw std::invalid_argument("voxel filter: size != nx * ny * nz");
}

// Applies op(line_in, length, line_out) to every line along each axis in turn; lines are
// gathered into contiguous buffers so the 1-D kernels stay simple.
template <typename T, typename Op>
void separable(std::vector<T>& v, const std::array<int, 3>& d, Op op) {
  const auto nx = static_cast<std::size_t>(d[0]), ny = static_cast<std::size_t>(d[1]),
             nz = static_cast<std::size_t>(d[2]);
  const std::array<std::size_t, 3> n = {nx, ny, nz};
  const std::array<std::size_t, 3> stride = {ny * nz, nz, 1};
  std::vector<T> in(std::max({nx, ny, nz})), out(in.size());
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::size_t a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const std::size_t len = n[axis], s = stride[axis];
    for (std::size_t a = 0; a < n[a1]; ++a)
      for (std::size_t b = 0; b < n[a2]; ++b) {
        const std::size_t base = a * stride[a1] + b * stride[a2];
        bool any = false;
        for (std::size_t x = 0; x < len; ++x) {
          in[x] = v[base + x * s];
          any = any || in[x] != T{};
        }
        if (!any) continue;  // an all-zero line stays zero under all three filters
        op(in, static_cast<int>(len), out);
        for (std::size_t x = 0; x < len; ++x) v[base + x * s] = out[x];
      }
  }
}

}  // namespace

void gaussianSmooth(std::vector<float>& volume, const std::array<int, 3>& dims, double sigma_vox) {
  checkSize(volume.size(), dims);
  if (!(sigma_vox > 0.0)) return;
  const int radius = static_cast<int>(4.0 * sigma_vox + 0.5);  // SciPy's truncate = 4
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    const double w = std::exp(-0.5 * t * t / (sigma_vox * sigma_vox));
    kernel[static_cast<std::size_t>(t + radius)] = w;
    sum += w;
  }
  for (double& w : kernel) w /= sum;
  separable(volume, dims, [&](const std::vector<float>& in, int r, std::vector<float>& out) {
    for (int x = 0; x < r; ++x) {
      double acc = 0.0;
      for (int t = -radius; t <= radius; ++t)
        acc += kernel[static_cast<std::size_t>(t + radius)] *
               in[static_cast<std::size_t>(std::clamp(x + t, 0, r - 1))];
      out[static_cast<std::size_t>(x)] = static_cast<float>(acc);
    }
  });
}

std::vector<float> maximumFilter(const std::vector<float>& volume, const std::array<int, 3>& dims,
                                 int size) {
  checkSize(volume.size(), dims);
  if (size < 1) throw std::invalid_argument("maximumFilter: size must be >= 1");
  const int lo = size / 2, hi = size - 1 - size / 2;
  std::vector<float> result = volume;
  separable(result, dims, [&](const std::vector<float>& in, int r, std::vector<float>& out) {
    for (int x = 0; x < r; ++x) {
      float m = in[static_cast<std::size_t>(x)];
      for (int t = std::max(0, x - lo); t <= std::min(r - 1, x + hi); ++t)
        m = std::max(m, in[static_cast<std::size_t>(t)]);
      out[static_cast<std::size_t>(x)] = m;
    }
  });
  return result;
}

void dilateCube(std::vector<std::uint8_t>& mask, const std::array<int, 3>& dims, int radius) {
  checkSize(mask.size(), dims);
  if (radius <= 0) return;
  separable(mask, dims, [&](const std::vector<std::uint8_t>& in, int r, std::vector<std::uint8_t>& out) {
    for (int x = 0; x < r; ++x) {
      std::uint8_t m = 0;
      for (int t = std::max(0, x - radius); t <= std::min(r - 1, x + radius) && !m; ++t)
        m = in[static_cast<std::size_t>(t)];
      out[static_cast<std::size_t>(x)] = m ? 1 : 0;
    }
  });
}

}  // namespace apm::core
