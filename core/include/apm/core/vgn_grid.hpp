#pragma once
// VGN's input grid from our TSDF, as VGN's TSDFVolume.get_grid builds it from Open3D's
// UniformTSDFVolume::ExtractVoxelPointCloud: a voxel is kept when observed (weight != 0) and
// -0.98 <= tsdf < 0.98, with value (tsdf + 1) / 2 in [0.01, 0.99); every other voxel is 0. Layout
// C order [x][y][z] like TsdfVolume (VGN saves it as shape (1, r, r, r), `.npz` key "grid").
// This is not our tsdf.npy, which keeps the raw TSDF in [-1, 1] with unobserved = -1.
#include <vector>

#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

inline constexpr float kVgnGridTsdfLimit = 0.98f;  // Open3D's cut-off for the voxel point cloud

// resolution^3 values (VgnNetwork needs the reference's 40).
[[nodiscard]] std::vector<float> vgnGrid(const TsdfVolume& volume);

}  // namespace apm::core
