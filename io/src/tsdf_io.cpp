#include "apm/io/tsdf_io.hpp"

#include <cmath>
#include <stdexcept>

#include "apm/io/config_json.hpp"
#include "apm/io/npy.hpp"

namespace apm::io {

using nlohmann::json;

std::string tsdfSidecarPath(const std::string& npy_path) {
  const std::size_t slash = npy_path.find_last_of('/');
  const std::size_t dot = npy_path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return npy_path + ".json";
  return npy_path.substr(0, dot) + ".json";
}

void saveTsdf(const core::TsdfVolume& volume, const std::string& npy_path) {
  const auto r = static_cast<std::size_t>(volume.resolution());
  NpyArray a;
  a.shape = {r, r, r};
  a.data.resize(volume.voxelCount());
  const auto& t = volume.tsdfData();
  const auto& w = volume.weightData();
  for (std::size_t n = 0; n < a.data.size(); ++n) a.data[n] = w[n] > 0.0f ? t[n] : -1.0f;
  const Eigen::Vector3d& o = volume.origin_W();
  const json side = {{"origin_m", {o.x(), o.y(), o.z()}},
                     {"voxel_size_m", volume.voxelSize_m()},
                     {"resolution", volume.resolution()},
                     {"truncation_m", volume.truncation_m()},
                     {"size_m", volume.config().size_m},
                     {"layout", "C order [x][y][z]"},
                     {"unobserved_value", -1}};
  writeNpy(npy_path, a);
  writeJsonFile(tsdfSidecarPath(npy_path), side);
}

core::TsdfVolume loadTsdf(const std::string& npy_path) {
  const std::string side_path = tsdfSidecarPath(npy_path);
  const json side = readJsonFile(side_path);
  const auto bad = [&](const std::string& field, const std::string& what) {
    return std::runtime_error(side_path + ": " + field + ": " + what);
  };
  if (!side.is_object()) throw bad("(root)", "expected a JSON object");
  const auto num = [&](const char* key) {
    const auto it = side.find(key);
    if (it == side.end()) throw bad(key, "missing");
    if (!it->is_number()) throw bad(key, "expected a number");
    const double v = it->get<double>();
    if (!std::isfinite(v)) throw bad(key, "must be finite");
    return v;
  };
  const auto it_origin = side.find("origin_m");
  if (it_origin == side.end()) throw bad("origin_m", "missing");
  if (!it_origin->is_array() || it_origin->size() != 3) throw bad("origin_m", "expected 3 numbers");
  Eigen::Vector3d origin;
  for (std::size_t n = 0; n < 3; ++n) {
    if (!(*it_origin)[n].is_number()) throw bad("origin_m", "expected 3 numbers");
    origin[static_cast<Eigen::Index>(n)] = (*it_origin)[n].get<double>();
  }
  if (!origin.allFinite()) throw bad("origin_m", "must be finite");
  const auto it_res = side.find("resolution");
  if (it_res == side.end()) throw bad("resolution", "missing");
  if (!it_res->is_number_integer()) throw bad("resolution", "expected an integer");
  const auto res64 = it_res->get<std::int64_t>();
  if (res64 < 2 || res64 > 512) throw bad("resolution", "must be in [2, 512]");
  core::TsdfVolume::Config cfg;
  cfg.resolution = static_cast<int>(res64);
  const double voxel = num("voxel_size_m");
  if (!(voxel > 0.0)) throw bad("voxel_size_m", "must be positive");
  cfg.size_m = voxel * cfg.resolution;
  if (side.contains("size_m")) {
    const double s = num("size_m");
    if (std::abs(s - cfg.size_m) > 1e-6 * std::max(1.0, s))
      throw bad("size_m", "disagrees with voxel_size_m * resolution");
    cfg.size_m = s;
  }
  cfg.truncation_m = num("truncation_m");
  if (!(cfg.truncation_m > 0.0)) throw bad("truncation_m", "must be positive");
  if (const auto it = side.find("layout"); it != side.end() &&
      (!it->is_string() || it->get<std::string>() != "C order [x][y][z]"))
    throw bad("layout", "expected \"C order [x][y][z]\"");

  const NpyArray a = readNpy(npy_path);
  const auto r = static_cast<std::size_t>(cfg.resolution);
  if (a.shape != std::vector<std::size_t>{r, r, r})
    throw std::runtime_error(npy_path + ": shape does not match resolution " +
                             std::to_string(cfg.resolution) + " from " + side_path);
  std::vector<float> tsdf(a.data.size()), weight(a.data.size());
  for (std::size_t n = 0; n < a.data.size(); ++n) {
    const float v = a.data[n];
    if (!std::isfinite(v) || v < -1.0f || v > 1.0f)
      throw std::runtime_error(npy_path + ": value at index " + std::to_string(n) +
                               " is outside [-1, 1]");
    const bool obs = v > -1.0f;
    tsdf[n] = obs ? v : 0.0f;
    weight[n] = obs ? 1.0f : 0.0f;
  }
  core::TsdfVolume volume(cfg, origin);
  volume.setData(std::move(tsdf), std::move(weight));
  return volume;
}

}  // namespace apm::io
