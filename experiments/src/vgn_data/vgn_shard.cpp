#include "apm/experiments/vgn_shard.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "apm/io/npy.hpp"
#include "apm/io/npz.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::experiments {

std::string vgnShardStem(std::uint64_t scene_index) {
  char name[32];
  std::snprintf(name, sizeof name, "scene_%06llu", static_cast<unsigned long long>(scene_index));
  return name;
}

std::string vgnShardNpzPath(const std::string& scenes_dir, std::uint64_t scene_index) {
  return (std::filesystem::path(scenes_dir) / (vgnShardStem(scene_index) + ".npz")).string();
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  io::writeFileBytes(tmp, bytes);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

namespace {

io::NpzMember array(const std::string& key, std::vector<std::size_t> shape, std::vector<float> data) {
  return {key + ".npy", io::encodeNpy({std::move(shape), std::move(data)})};
}

std::vector<io::NpzMember> shardMembers(const VgnSceneData& d, const VgnDataConfig& config) {
  const std::size_t n = d.grasps.size(), r = static_cast<std::size_t>(config.grid_resolution);
  const std::size_t yaws = static_cast<std::size_t>(config.yaws_per_point);
  std::vector<float> pos, quat, width, label, yaw, target;
  for (const VgnGraspSample& g : d.grasps) {
    pos.insert(pos.end(), g.pos_voxel.data(), g.pos_voxel.data() + 3);
    quat.insert(quat.end(), g.quat_wxyz.data(), g.quat_wxyz.data() + 4);
    width.push_back(g.width_m);
    label.push_back(g.label ? 1.0f : 0.0f);
    for (const std::uint8_t s : g.yaw_success) yaw.push_back(static_cast<float>(s));
    target.push_back(static_cast<float>(g.target_object));
  }
  return {array("grid", {1, r, r, r}, d.grid), array("pos_voxel", {n, 3}, pos),
          array("quat_wxyz", {n, 4}, quat),    array("width_m", {n}, width),
          array("label", {n}, label),          array("yaw_success", {n, yaws}, yaw),
          array("target_object", {n}, target)};
}

nlohmann::json matrixRows(const Eigen::Isometry3d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) rows.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
  return rows;
}

nlohmann::json shardJson(const VgnSceneData& d, const VgnDataConfig& config) {
  nlohmann::json views = nlohmann::json::array();
  for (const Eigen::Isometry3d& T : d.views_T_W_C) views.push_back(matrixRows(T));
  const Eigen::Vector3d& o = d.workspace.origin_W;
  return {{"scene_index", d.scene_index},
          {"scene_seed", d.scene_seed},
          {"kind", vgnSceneKindName(d.kind)},
          {"attempts", d.attempts},
          {"objects_drawn", d.workspace.objects_drawn},
          {"objects", d.workspace.scene.objects.size()},
          {"rested", d.workspace.rested},
          {"workspace_origin_W_m", {o.x(), o.y(), o.z()}},
          {"workspace_size_m", config.workspace_size_m},
          {"voxel_size_m", config.gridVoxel_m()},
          {"views_T_W_C", views},
          {"cloud_points", d.cloud_points},
          {"grasps", d.grasps.size()},
          {"positives", d.positives()},
          {"scene", sim::sceneToJson(d.workspace.scene)}};
}

}  // namespace

void writeVgnShard(const std::string& scenes_dir, const VgnSceneData& data,
                   const VgnDataConfig& config) {
  const std::filesystem::path dir(scenes_dir);
  const std::string stem = vgnShardStem(data.scene_index);
  writeFileAtomically((dir / (stem + ".json")).string(), shardJson(data, config).dump(2) + "\n");
  writeFileAtomically((dir / (stem + ".npz")).string(),
                      io::encodeNpzMembers(shardMembers(data, config), io::NpzMethod::Deflated));
}

namespace {

const io::NpyArray& member(const std::map<std::string, io::NpyArray>& arrays,
                           const std::string& key, std::size_t rows, std::size_t cols,
                           const std::string& path) {
  const auto it = arrays.find(key);
  if (it == arrays.end()) throw std::runtime_error(path + ": no array '" + key + "'");
  const io::NpyArray& a = it->second;
  const bool matrix = cols > 0;
  if (a.shape.empty() || a.shape[0] != rows || a.shape.size() != (matrix ? 2u : 1u) ||
      (matrix && a.shape[1] != cols))
    throw std::runtime_error(path + ": array '" + key + "' has the wrong shape");
  return a;
}

}  // namespace

VgnShard readVgnShard(const std::string& npz_path) {
  std::map<std::string, io::NpyArray> arrays;
  try {
    arrays = io::decodeNpzArrays(io::readFileBytes(npz_path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(npz_path + ": " + e.what());
  }
  VgnShard shard;
  const auto grid = arrays.find("grid");
  if (grid == arrays.end()) throw std::runtime_error(npz_path + ": no array 'grid'");
  shard.grid_shape = grid->second.shape;
  shard.grid = grid->second.data;
  const auto label_it = arrays.find("label");
  if (label_it == arrays.end() || label_it->second.shape.size() != 1)
    throw std::runtime_error(npz_path + ": no array 'label' of shape (n,)");
  const std::size_t n = label_it->second.shape[0];
  const auto& pos = member(arrays, "pos_voxel", n, 3, npz_path).data;
  const auto& quat = member(arrays, "quat_wxyz", n, 4, npz_path).data;
  const auto& width = member(arrays, "width_m", n, 0, npz_path).data;
  const auto& label = label_it->second.data;
  const auto yaw_it = arrays.find("yaw_success");
  if (yaw_it == arrays.end() || yaw_it->second.shape.size() != 2)
    throw std::runtime_error(npz_path + ": no array 'yaw_success' of shape (n, yaws)");
  const std::size_t yaws = yaw_it->second.shape[1];
  const auto& yaw = member(arrays, "yaw_success", n, yaws, npz_path).data;
  const auto& target = member(arrays, "target_object", n, 0, npz_path).data;
  for (std::size_t i = 0; i < n; ++i) {
    VgnGraspSample g;
    g.pos_voxel = Eigen::Vector3f(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    g.quat_wxyz = Eigen::Vector4f(quat[4 * i], quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3]);
    g.width_m = width[i];
    g.label = label[i] != 0.0f;
    for (std::size_t k = 0; k < yaws; ++k) g.yaw_success.push_back(yaw[i * yaws + k] != 0.0f);
    g.target_object = static_cast<int>(target[i]);
    shard.grasps.push_back(std::move(g));
  }
  return shard;
}

}  // namespace apm::experiments
