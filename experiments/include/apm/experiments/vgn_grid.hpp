#pragma once
// VGN's network input from a TSDF: what vgn.perception.TSDFVolume.get_grid returns. Open3D's
// ExtractVoxelPointCloud keeps the voxels with weight != 0 and -0.98 <= tsdf < 0.98 and colours
// them (tsdf + 1) / 2; get_grid writes those values into a zero grid. So: shape (1, r, r, r),
// C order [x][y][z] (TsdfVolume's layout), values in [0, 1], 0 where unobserved or far from the
// surface. (Our tsdf.npy export is a different convention: [-1, 1], unobserved -1.)
#include <vector>

#include "apm/core/tsdf_volume.hpp"

namespace apm::experiments {

[[nodiscard]] std::vector<float> vgnGrid(const core::TsdfVolume& volume);

}  // namespace apm::experiments
