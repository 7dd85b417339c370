#include "apm/experiments/vgn_grid.hpp"

namespace apm::experiments {

std::vector<float> vgnGrid(const core::TsdfVolume& volume) {
  const std::vector<float>& tsdf = volume.tsdfData();
  const std::vector<float>& weight = volume.weightData();
  std::vector<float> grid(tsdf.size(), 0.0f);
  for (std::size_t n = 0; n < tsdf.size(); ++n) {
    const float f = tsdf[n];
    // In double, as Open3D computes the colour before VGN stores it as float32.
    if (weight[n] != 0.0f && f < 0.98f && f >= -0.98f)
      grid[n] = static_cast<float>((static_cast<double>(f) + 1.0) * 0.5);
  }
  return grid;
}

}  // namespace apm::experiments
