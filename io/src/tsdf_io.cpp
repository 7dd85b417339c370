#include "apm/io/tsdf_io.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apm/io/config_json.hpp"
#include "apm/io/json_field_reader.hpp"
#include "apm/io/npy.hpp"

namespace apm::io {

using nlohmann::json;
using apm::json::ErrorKind;

namespace {

constexpr const char* kLayout = "C order [x][y][z]";

struct Sidecar {
  core::TsdfVolume::Config config;
  Eigen::Vector3d origin_m;
};

// The grid's geometry; every error a JsonError at "<sidecar path>.<field>". Fields it does not
// know are ignored: the sidecar is exchanged with other tools, which may add their own.
Sidecar readSidecar(const json& side, const std::string& side_path) {
  FieldReader r(side, side_path);
  Sidecar s;
  s.origin_m = r.required("origin_m").vector<3>();
  s.config.resolution = static_cast<int>(r.required("resolution").integer(2, 512));
  const double voxel_m = r.required("voxel_size_m").number();
  if (!(voxel_m > 0.0)) r.fail("voxel_size_m", "must be positive");
  s.config.size_m = voxel_m * s.config.resolution;
  if (const auto v = r.optional("size_m")) {
    const double size_m = v->number();
    if (std::abs(size_m - s.config.size_m) > 1e-6 * std::max(1.0, size_m))
      v->fail(ErrorKind::OutOfRange, "disagrees with voxel_size_m * resolution");
    s.config.size_m = size_m;
  }
  s.config.truncation_m = r.required("truncation_m").number();
  if (!(s.config.truncation_m > 0.0)) r.fail("truncation_m", "must be positive");
  if (const auto v = r.optional("layout"); v && v->string() != kLayout)
    v->fail(ErrorKind::OutOfRange, std::string("expected \"").append(kLayout).append("\""));
  return s;
}

}  // namespace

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
                     {"layout", kLayout},
                     {"unobserved_value", -1}};
  writeNpy(npy_path, a);
  writeJsonFile(tsdfSidecarPath(npy_path), side);
}

core::TsdfVolume loadTsdf(const std::string& npy_path) {
  const std::string side_path = tsdfSidecarPath(npy_path);
  const Sidecar side = readSidecar(readJsonFile(side_path), side_path);
  const core::TsdfVolume::Config& cfg = side.config;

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
  core::TsdfVolume volume(cfg, side.origin_m);
  volume.setData(std::move(tsdf), std::move(weight));
  return volume;
}

}  // namespace apm::io
