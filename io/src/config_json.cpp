#include "apm/io/config_json.hpp"

#include "apm/io/json_field_reader.hpp"
#include "apm/io/npy.hpp"  // readFileBytes, writeFileBytes

namespace apm::io {

using nlohmann::json;

namespace {

void readIntrinsics(FieldReader& r, core::CameraIntrinsics& c) {
  r.integer("width_px", c.width_px);
  r.integer("height_px", c.height_px);
  r.number("fx_px", c.fx_px);
  r.number("fy_px", c.fy_px);
  r.number("cx_px", c.cx_px);
  r.number("cy_px", c.cy_px);
}

}  // namespace

json toJson(const core::CameraIntrinsics& c) {
  return {{"width_px", c.width_px}, {"height_px", c.height_px}, {"fx_px", c.fx_px},
          {"fy_px", c.fy_px},       {"cx_px", c.cx_px},         {"cy_px", c.cy_px}};
}

json toJson(const core::CameraConfig& c) {
  return {{"intrinsics", toJson(c.intrinsics)}, {"near_m", c.near_m}, {"far_m", c.far_m}};
}

json toJson(const core::TsdfVolume::Config& c) {
  return {{"size_m", c.size_m},
          {"resolution", c.resolution},
          {"truncation_m", c.truncation_m},
          {"num_threads", c.num_threads}};
}

json toJson(const core::NavigationMap::Config& c) {
  return {{"size_m", c.size_m},
          {"cell_m", c.cell_m},
          {"centre_W", {c.centre_W.x(), c.centre_W.y()}},
          {"min_z_m", c.min_z_m},
          {"max_z_m", c.max_z_m},
          {"voxel_z_m", c.voxel_z_m},
          {"floor_max_z_m", c.floor_max_z_m},
          {"min_obstacle_z_m", c.min_obstacle_z_m},
          {"max_obstacle_z_m", c.max_obstacle_z_m},
          {"max_range_m", c.max_range_m},
          {"pixel_stride", c.pixel_stride},
          {"surface_fill_max_gap_m", c.surface_fill_max_gap_m},
          {"log_odds_hit", c.log_odds_hit},
          {"log_odds_miss", c.log_odds_miss},
          {"log_odds_min", c.log_odds_min},
          {"log_odds_max", c.log_odds_max},
          {"occupied_log_odds", c.occupied_log_odds},
          {"free_log_odds", c.free_log_odds}};
}

void fromJson(const json& j, core::CameraIntrinsics& out) {
  core::CameraIntrinsics c;
  FieldReader r(j, "CameraIntrinsics");
  readIntrinsics(r, c);
  r.finish();
  r.validate(c.validate());
  out = c;
}

void fromJson(const json& j, core::CameraConfig& out) {
  core::CameraConfig c;
  FieldReader r(j, "CameraConfig");
  if (const json* in = r.find("intrinsics")) {
    FieldReader ri(*in, "CameraConfig.intrinsics");
    readIntrinsics(ri, c.intrinsics);
    ri.finish();
    ri.validate(c.intrinsics.validate());
  }
  r.number("near_m", c.near_m);
  r.number("far_m", c.far_m);
  r.finish();
  r.validate(c.validate());
  out = c;
}

// The readers live with the planner configs (planner_config_json.cpp), which embed these two;
// here they start from the defaults.
void fromJson(const json& j, core::TsdfVolume::Config& out) {
  core::TsdfVolume::Config c;
  fromJson(j, c, "TsdfVolume::Config");
  out = c;
}

void fromJson(const json& j, core::NavigationMap::Config& out) {
  core::NavigationMap::Config c;
  fromJson(j, c, "NavigationMap::Config");
  out = c;
}

// A file that cannot be read is std::runtime_error (readFileBytes); one that is not JSON is a
// JsonError naming the path.
json readJsonFile(const std::string& path) { return apm::json::parse(readFileBytes(path), path); }

void writeJsonFile(const std::string& path, const json& j) { writeFileBytes(path, j.dump(2) + "\n"); }

}  // namespace apm::io
