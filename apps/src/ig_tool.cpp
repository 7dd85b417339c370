#include "apm/app/ig_tool.hpp"

#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "apm/app/command_line.hpp"
#include "apm/io/config_json.hpp"
#include "apm/io/json_field_reader.hpp"
#include "apm/io/tsdf_io.hpp"

namespace apm::app {

using nlohmann::json;

namespace {

constexpr const char* kUsage = R"(usage: actpermoma-ig REQUEST.json [--grid FILE.npy] [--threads N] [--out FILE]

Rear-side information gain of camera views over a saved TSDF grid (.npy + .json), as JSON.
  REQUEST.json   {"grid", "target_box": {"min_m", "max_m"}, "intrinsics"?, "config"?,
                  "views": [{"position_m": [x,y,z], "quaternion_wxyz": [w,x,y,z]} | {"T_W_C": 4x4 rows}]}
  --grid FILE    overrides the request's grid
  --threads N    views scored in parallel (1..256)
  --out FILE     write the JSON there instead of stdout
)";

Eigen::Vector3d vec3(const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw std::runtime_error(what + ": expected an array of 3 numbers");
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw std::runtime_error(what + ": expected an array of 3 numbers");
    out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
  }
  if (!out.allFinite()) throw std::runtime_error(what + ": must be finite");
  return out;
}

Eigen::Isometry3d parseView(const json& v, const std::string& ctx) {
  io::FieldReader r(v, ctx);
  const json* position = r.find("position_m");
  const json* quaternion = r.find("quaternion_wxyz");
  const json* matrix = r.find("T_W_C");
  r.finish();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (matrix) {
    if (position || quaternion)
      throw std::runtime_error(ctx + ": give either T_W_C or position_m + quaternion_wxyz");
    if (!matrix->is_array() || matrix->size() != 4)
      throw std::runtime_error(ctx + ".T_W_C: expected 4 rows of 4 numbers");
    Eigen::Matrix4d m;
    for (std::size_t i = 0; i < 4; ++i) {
      const json& row = (*matrix)[i];
      if (!row.is_array() || row.size() != 4)
        throw std::runtime_error(ctx + ".T_W_C: expected 4 rows of 4 numbers");
      for (std::size_t c = 0; c < 4; ++c) {
        if (!row[c].is_number()) throw std::runtime_error(ctx + ".T_W_C: expected 4 rows of 4 numbers");
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = row[c].get<double>();
      }
    }
    if (!m.allFinite()) throw std::runtime_error(ctx + ".T_W_C: must be finite");
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    if (!(m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(1e-6) ||
        !(R.transpose() * R - Eigen::Matrix3d::Identity()).isZero(1e-6) || R.determinant() < 0.0)
      throw std::runtime_error(ctx + ".T_W_C: not a rigid transform (rotation must be orthonormal "
                                     "with determinant +1, last row 0 0 0 1)");
    T.linear() = R;
    T.translation() = m.topRightCorner<3, 1>();
    return T;
  }
  if (!position || !quaternion)
    throw std::runtime_error(ctx + ": needs position_m and quaternion_wxyz (or T_W_C)");
  T.translation() = vec3(*position, ctx + ".position_m");
  if (!quaternion->is_array() || quaternion->size() != 4)
    throw std::runtime_error(ctx + ".quaternion_wxyz: expected an array of 4 numbers");
  double q[4];
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(*quaternion)[i].is_number())
      throw std::runtime_error(ctx + ".quaternion_wxyz: expected an array of 4 numbers");
    q[i] = (*quaternion)[i].get<double>();
  }
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  const double norm = quat.norm();
  if (!std::isfinite(norm) || norm < 0.5 || norm > 2.0)
    throw std::runtime_error(ctx + ".quaternion_wxyz: norm " + std::to_string(norm) +
                             " is not near 1 (finite, in [0.5, 2])");
  T.linear() = quat.normalized().toRotationMatrix();
  return T;
}

}  // namespace

json toJson(const core::InformationGainConfig& c) {
  return {{"pixel_step_px", c.pixel_step_px},
          {"pixel_step_range_m", c.pixel_step_range_m},
          {"ray_start_before_box_m", c.ray_start_before_box_m},
          {"ray_end_after_box_m", c.ray_end_after_box_m},
          {"march_step_voxels", c.march_step_voxels},
          {"box_margin_m", {c.box_margin_m.x(), c.box_margin_m.y(), c.box_margin_m.z()}},
          {"observed_band_limit", c.observed_band_limit},
          {"num_threads", c.num_threads}};
}

void fromJson(const json& j, core::InformationGainConfig& out) {
  core::InformationGainConfig c;
  io::FieldReader r(j, "InformationGainConfig");
  r.number("pixel_step_px", c.pixel_step_px);
  r.number("pixel_step_range_m", c.pixel_step_range_m);
  r.number("ray_start_before_box_m", c.ray_start_before_box_m);
  r.number("ray_end_after_box_m", c.ray_end_after_box_m);
  r.number("march_step_voxels", c.march_step_voxels);
  if (const json* m = r.find("box_margin_m")) c.box_margin_m = vec3(*m, "InformationGainConfig.box_margin_m");
  r.number("observed_band_limit", c.observed_band_limit);
  r.integer("num_threads", c.num_threads);
  r.finish();
  r.validate(c.validate());
  out = c;
}

IgToolRequest parseIgRequest(const json& j, const std::string& base_dir) {
  IgToolRequest q;
  io::FieldReader r(j, "request");
  std::string grid;
  r.string("grid", grid);
  const json* box = r.find("target_box");
  const json* intrinsics = r.find("intrinsics");
  const json* config = r.find("config");
  const json* views = r.find("views");
  r.finish();
  if (grid.empty()) r.fail("grid", "missing (path of the .npy grid)");
  const std::filesystem::path gp(grid);
  q.grid_path = gp.is_absolute() ? gp.string() : (std::filesystem::path(base_dir) / gp).string();
  if (!box) r.fail("target_box", "missing ({\"min_m\": [x, y, z], \"max_m\": [x, y, z]})");
  {
    io::FieldReader rb(*box, "request.target_box");
    const json* lo = rb.find("min_m");
    const json* hi = rb.find("max_m");
    rb.finish();
    if (!lo || !hi) throw std::runtime_error("request.target_box: needs min_m and max_m");
    q.target_box_W = {vec3(*lo, "request.target_box.min_m"), vec3(*hi, "request.target_box.max_m")};
    if ((q.target_box_W.min_m.array() > q.target_box_W.max_m.array()).any())
      throw std::runtime_error("request.target_box: min_m must not exceed max_m");
  }
  if (intrinsics) io::fromJson(*intrinsics, q.intrinsics);
  if (config) fromJson(*config, q.config);
  if (!views) r.fail("views", "missing (a list of camera poses)");
  if (!views->is_array()) r.fail("views", "expected an array of poses");
  for (std::size_t n = 0; n < views->size(); ++n)
    q.T_W_C.push_back(parseView((*views)[n], "request.views[" + std::to_string(n) + "]"));
  return q;
}

json runIgRequest(const IgToolRequest& q) {
  const core::TsdfVolume volume = io::loadTsdf(q.grid_path);
  const core::RearSideInformationGain ig(volume, q.target_box_W, q.config);
  const std::vector<std::int64_t> gains = ig.gains(q.T_W_C, q.intrinsics);
  json views = json::array();
  for (std::size_t n = 0; n < gains.size(); ++n) views.push_back({{"index", n}, {"ig", gains[n]}});
  return {{"grid", q.grid_path},
          {"countable_voxels", ig.countableVoxels()},
          {"ig", gains},
          {"views", views},
          {"config", toJson(q.config)},
          {"intrinsics", io::toJson(q.intrinsics)}};
}

int igToolMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl;
  try {
    cl = parseCommandLine(args, {"grid", "threads", "out"}, {"help"});
  } catch (const std::exception& e) {
    err << "actpermoma-ig: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (hasSwitch(cl, "help")) {
    out << kUsage;
    return 0;
  }
  if (cl.command.empty()) {
    err << "actpermoma-ig: missing the request file\n" << kUsage;
    return 2;
  }
  try {
    const std::filesystem::path request_path(cl.command);
    IgToolRequest q = parseIgRequest(io::readJsonFile(request_path.string()),
                                     request_path.parent_path().empty()
                                         ? std::string(".")
                                         : request_path.parent_path().string());
    if (const auto grid = stringFlag(cl, "grid")) q.grid_path = *grid;
    if (const auto threads = intFlag(cl, "threads", 1, 256)) q.config.num_threads = static_cast<int>(*threads);
    const json result = runIgRequest(q);
    if (const auto path = stringFlag(cl, "out")) {
      std::ofstream f(*path);
      f << result.dump(2) << "\n";
      if (!f) throw std::runtime_error("cannot write " + *path);
    } else {
      out << result.dump(2) << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    err << "actpermoma-ig: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace apm::app
