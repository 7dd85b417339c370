#pragma once
// A TSDF grid on disk: <name>.npy holds the normalised TSDF as float32 of shape (res, res, res),
// C order [x][y][z] (= TsdfVolume's index layout), values in [-1, 1] with unobserved = -1 (the
// reference's convention); <name>.json next to it holds
//   {"origin_m": [x, y, z], "voxel_size_m": v, "resolution": r, "truncation_m": t,
//    "size_m": s, "layout": "C order [x][y][z]", "unobserved_value": -1}.
// The JSON path is the .npy path with its extension replaced by ".json".
#include <string>

#include "apm/core/tsdf_volume.hpp"

namespace apm::io {

[[nodiscard]] std::string tsdfSidecarPath(const std::string& npy_path);
void saveTsdf(const core::TsdfVolume& volume, const std::string& npy_path);
// Rebuilds a volume: voxels with value > -1 become observed with weight 1, the rest unobserved
// (the file does not keep weights). Throws std::runtime_error for a missing, malformed or
// inconsistent file pair (shape vs resolution, values outside [-1, 1], bad sidecar fields).
[[nodiscard]] core::TsdfVolume loadTsdf(const std::string& npy_path);

}  // namespace apm::io
