#include "apm/io/vgn_detector_config_json.hpp"

#include <array>
#include <utility>

#include "apm/io/json_field_reader.hpp"
#include "apm/io/planner_config_json.hpp"  // the gripper's (de)serialisation

namespace apm::io {

using nlohmann::json;

namespace {

constexpr std::array<EnumName<core::VgnGemmKernel>, 4> kKernels{{
    {core::VgnGemmKernel::Best, "best"},
    {core::VgnGemmKernel::Eigen, "eigen"},
    {core::VgnGemmKernel::Avx2, "avx2"},
    {core::VgnGemmKernel::Avx512, "avx512"},
}};

template <class T>
void readObject(const json& j, T& c, const std::string& context);

template <class T>
void nested(FieldReader& r, const std::string& key, T& member) {
  if (const json* v = r.find(key)) readObject(*v, member, r.context() + "." + key);
}

void read(FieldReader& r, core::VgnPostprocessConfig& c) {
  r.number("quality_sigma_voxels", c.quality_sigma_voxels);
  r.integer("surface_band_voxels", c.surface_band_voxels);
  r.number("min_width_voxels", c.min_width_voxels);
  r.number("max_width_voxels", c.max_width_voxels);
  r.number("quality_threshold", c.quality_threshold);
  r.integer("nms_window_voxels", c.nms_window_voxels);
}

void read(FieldReader& r, core::VgnGraspDetectorConfig& c) {
  if (const json* v = r.find("gripper")) fromJson(*v, c.gripper, r.context() + ".gripper");
  nested(r, "postprocess", c.postprocess);
  r.number("min_height_above_origin_m", c.min_height_above_origin_m);
  r.number("max_approach_up_z", c.max_approach_up_z);
  r.boolean("reject_top_grasps", c.reject_top_grasps);
  r.number("top_grasp_min_down_z", c.top_grasp_min_down_z);
  r.boolean("filter_before_selection", c.filter_before_selection);
}

void read(FieldReader& r, core::VgnNetworkConfig& c) {
  r.integer("num_threads", c.num_threads);
  r.enumeration("kernel", c.kernel, kKernels);
}

// Reads one object into c in place, rejects unknown fields, then validates (the message's first
// field moved into the path, as planner_config_json does).
template <class T>
void readObject(const json& j, T& c, const std::string& context) {
  FieldReader r(j, context);
  read(r, c);
  r.finish();
  r.validateFields(c.validate());
}

// On a copy, so `out` is untouched when anything fails.
template <class T>
void load(const json& j, T& out, const std::string& context) {
  T c = out;
  readObject(j, c, context);
  out = std::move(c);
}

template <class T>
void loadDefaults(const json& j, T& out, const std::string& context) {
  T c{};
  load(j, c, context);
  out = std::move(c);
}

}  // namespace

json toJson(const core::VgnPostprocessConfig& c) {
  return {{"quality_sigma_voxels", c.quality_sigma_voxels},
          {"surface_band_voxels", c.surface_band_voxels},
          {"min_width_voxels", c.min_width_voxels},
          {"max_width_voxels", c.max_width_voxels},
          {"quality_threshold", c.quality_threshold},
          {"nms_window_voxels", c.nms_window_voxels}};
}

json toJson(const core::VgnGraspDetectorConfig& c) {
  return {{"gripper", toJson(c.gripper)},
          {"postprocess", toJson(c.postprocess)},
          {"min_height_above_origin_m", c.min_height_above_origin_m},
          {"max_approach_up_z", c.max_approach_up_z},
          {"reject_top_grasps", c.reject_top_grasps},
          {"top_grasp_min_down_z", c.top_grasp_min_down_z},
          {"filter_before_selection", c.filter_before_selection}};
}

json toJson(const core::VgnNetworkConfig& c) {
  return {{"num_threads", c.num_threads}, {"kernel", enumName(c.kernel, kKernels)}};
}

void fromJson(const json& j, core::VgnPostprocessConfig& out) {
  loadDefaults(j, out, "VgnPostprocessConfig");
}
void fromJson(const json& j, core::VgnGraspDetectorConfig& out) {
  loadDefaults(j, out, "VgnGraspDetectorConfig");
}
void fromJson(const json& j, core::VgnNetworkConfig& out) {
  loadDefaults(j, out, "VgnNetworkConfig");
}

void fromJson(const json& j, core::VgnPostprocessConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::VgnGraspDetectorConfig& out, const std::string& context) {
  load(j, out, context);
}
void fromJson(const json& j, core::VgnNetworkConfig& out, const std::string& context) {
  load(j, out, context);
}

}  // namespace apm::io
