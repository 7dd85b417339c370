#pragma once
// JSON (de)serialisation of the configuration structs, in one place.
// toJson writes every field. fromJson starts from the in-class defaults, so a field left out
// keeps its default; an unknown field, a field of the wrong type, or a config that fails its
// validate() throws std::runtime_error naming the struct and the field, e.g.
// "TsdfVolume::Config.size_m: expected a number".
// The planner's structs (ActPerMoMaConfig and all it nests, the baselines' configs, the grasp
// detector's) are in planner_config_json.hpp, included here so fromJson<T> below sees them.
#include <string>

#include <nlohmann/json.hpp>

#include "apm/core/camera.hpp"
#include "apm/core/navigation_map.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/io/planner_config_json.hpp"

namespace apm::io {

[[nodiscard]] nlohmann::json toJson(const core::CameraIntrinsics& c);
[[nodiscard]] nlohmann::json toJson(const core::CameraConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::TsdfVolume::Config& c);
[[nodiscard]] nlohmann::json toJson(const core::NavigationMap::Config& c);

void fromJson(const nlohmann::json& j, core::CameraIntrinsics& out);
void fromJson(const nlohmann::json& j, core::CameraConfig& out);
void fromJson(const nlohmann::json& j, core::TsdfVolume::Config& out);
void fromJson(const nlohmann::json& j, core::NavigationMap::Config& out);

template <class T>
[[nodiscard]] T fromJson(const nlohmann::json& j) {
  T out{};
  fromJson(j, out);
  return out;
}

// Parses a JSON file (std::runtime_error with path and parser message on failure).
[[nodiscard]] nlohmann::json readJsonFile(const std::string& path);
void writeJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace apm::io
