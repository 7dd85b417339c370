#pragma once
// Filters on a dense voxel block of dims (nx, ny, nz) stored x-major like TsdfVolume
// ((i * ny + j) * nz + k): the post-processing VGN applies to its quality volume, with SciPy's
// ndimage semantics so the same parameters mean the same thing. A block cut out of a larger
// grid gives the same values as the whole grid where its border is either the grid's border or
// a margin of zeros at least the filter's radius wide.
#include <array>
#include <cstdint>
#include <vector>

namespace apm::core {

// scipy.ndimage.gaussian_filter(volume, sigma, mode="nearest", truncate=4.0): separable, the
// kernel normalised to sum 1, borders extended with the edge value.
void gaussianSmooth(std::vector<float>& volume, const std::array<int, 3>& dims, double sigma_vox);

// scipy.ndimage.maximum_filter(volume, size) with mode "nearest" (for max filters "reflect", SciPy's
// default, gives the same result): the window spans [x - size/2, x + size - 1 - size/2] per axis.
[[nodiscard]] std::vector<float> maximumFilter(const std::vector<float>& volume,
                                               const std::array<int, 3>& dims, int size);

// Sets every voxel within Chebyshev distance radius of a set voxel (a cube dilation).
void dilateCube(std::vector<std::uint8_t>& mask, const std::array<int, 3>& dims, int radius);

}  // namespace apm::core
