#pragma once
// JSON (de)serialisation of the learnt grasp detector's configuration (core/vgn_*.hpp), in the
// scheme of planner_config_json.hpp (and defined in planner_config_json.cpp, with its readers):
// toJson writes every field under its C++ name; fromJson starts from `out` (the in-class
// defaults for the one-argument form), so a field left out keeps its value; an unknown field, a wrong type, an unknown kernel name or a struct failing its
// validate() throws apm::json::JsonError (std::invalid_argument) naming the full path, e.g.
// "VgnGraspDetectorConfig.postprocess.quality_threshold: ...". `out` is only assigned when
// everything read and validated.
//   VgnGemmKernel  "best", "eigen", "avx2", "avx512"
//   GraspFilterPoints  "reference", "contact_centre" (VgnGraspDetectorConfig.filter_points)
#include <string>

#include <nlohmann/json.hpp>

#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/core/vgn_network.hpp"
#include "apm/core/vgn_postprocess.hpp"

namespace apm::io {

[[nodiscard]] nlohmann::json toJson(const core::VgnPostprocessConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::VgnGraspDetectorConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::VgnNetworkConfig& c);

// Errors name the struct ("VgnPostprocessConfig.nms_window_voxels: ...").
void fromJson(const nlohmann::json& j, core::VgnPostprocessConfig& out);
void fromJson(const nlohmann::json& j, core::VgnGraspDetectorConfig& out);
void fromJson(const nlohmann::json& j, core::VgnNetworkConfig& out);

// Errors name `context`; fields left out keep `out`'s values.
void fromJson(const nlohmann::json& j, core::VgnPostprocessConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::VgnGraspDetectorConfig& out,
              const std::string& context);
void fromJson(const nlohmann::json& j, core::VgnNetworkConfig& out, const std::string& context);

}  // namespace apm::io
