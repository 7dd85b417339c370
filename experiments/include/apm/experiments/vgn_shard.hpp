#pragma once
// One finished scene on disk, in DIR/scenes/:
//   scene_000123.npz   the data (np.load reads it), every array float32, C order, n = grasps:
//     grid (1, r, r, r)      VGN's network input (vgn_grid.hpp)
//     pos_voxel (n, 3)       VGN frame origin / voxel size in the workspace frame (VGN's i, j, k;
//                            round() gives the voxel index)
//     quat_wxyz (n, 4)       grasp orientation (workspace axes = world axes)
//     width_m (n,)           opening (VGN's loader divides by the voxel size)
//     label (n,)             1 success, 0 failure
//     yaw_success (n, yaws)  each tried yaw, 1 = success
//     target_object (n,)     index into the JSON's scene.objects of the object judged
//   scene_000123.json  what made it: index, seeds, kind, workspace origin, voxel size, the views,
//                      counts and the scene (sceneToJson; its target_index is unused).
// Each file goes to a temporary name and is renamed into place, the JSON first: a scene is
// finished exactly when its .npz exists, and a killed writer leaves no partial .npz.
#include <cstdint>
#include <string>
#include <vector>

#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_scene_data.hpp"

namespace apm::experiments {

[[nodiscard]] std::string vgnShardStem(std::uint64_t scene_index);  // "scene_000123"
[[nodiscard]] std::string vgnShardNpzPath(const std::string& scenes_dir, std::uint64_t scene_index);

// Throws std::runtime_error naming the path when a file cannot be written.
void writeVgnShard(const std::string& scenes_dir, const VgnSceneData& data,
                   const VgnDataConfig& config);

struct VgnShard {
  std::vector<std::size_t> grid_shape;
  std::vector<float> grid;
  std::vector<VgnGraspSample> grasps;
};

// Throws std::runtime_error naming the path and the key for a missing, malformed or
// inconsistent file.
[[nodiscard]] VgnShard readVgnShard(const std::string& npz_path);

// Writes bytes to path + ".tmp" and renames it to path (throws std::runtime_error naming it).
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace apm::experiments
