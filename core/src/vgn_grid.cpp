#include "apm/core/vgn_grid.hpp"

namespace apm::core {

std::vector<float> vgnGrid(const TsdfVolume& volume) {
  const std::vector<float>& tsdf = volume.tsdfData();
  const std::vector<float>& weight = volume.weightData();
  std::vector<float> grid(tsdf.size(), 0.0f);
  for (std::size_t n = 0; n < tsdf.size(); ++n) {
    const float f = tsdf[n];
    if (weight[n] != 0.0f && f < kVgnGridTsdfLimit && f >= -kVgnGridTsdfLimit)
      grid[n] = static_cast<float>((static_cast<double>(f) + 1.0) * 0.5);  // Open3D sums in double
  }
  return grid;
}

}  // namespace apm::core
