#pragma once
// Scenes as JSON. Doubles are printed shortest-round-trip by nlohmann, so
// sceneFromJson(sceneToJson(s)) == s exactly. Parsing validates every field and throws
// std::invalid_argument whose message starts with the bad field's path, e.g.
// "scene.objects[2].pose.position_m: expected 3 numbers".
//
// {"version": 1, "kind": "simple|complex|complex_hard|complex_occluded", "seed": <uint64>,
//  "robot_start": {"x_m", "y_m", "yaw_rad"}, "floor_size_m",
//  "table": {"center_xy_m": [x, y], "yaw_rad", "top_size_m": [x, y], "height_m", "thickness_m",
//            "leg_size_m", "leg_inset_m"},
//  "obstacles": [{"center_xy_m": [x, y], "yaw_rad", "size_m": [x, y, z]}],
//  "objects": [{"id": "025_mug", "pose": {"position_m": [x, y, z], "orientation_wxyz": [w,x,y,z]}}],
//  "target_index", "target_rough_box": {"min_m": [x, y, z], "max_m": [x, y, z]}}
#include <string>

#include <nlohmann/json.hpp>

#include "apm/sim/scene.hpp"

namespace apm::sim {

nlohmann::json sceneToJson(const Scene& scene);
std::string sceneToJsonText(const Scene& scene, int indent = 2);

// Ids are checked against catalog; the target must be a model that may be the target.
Scene sceneFromJson(const nlohmann::json& j, const ObjectCatalog& catalog = ycbCatalog());
// A JSON syntax error becomes std::invalid_argument("scene: ...").
Scene sceneFromJsonText(const std::string& text, const ObjectCatalog& catalog = ycbCatalog());

// File forms; std::runtime_error if the file cannot be opened or written.
void saveSceneJson(const Scene& scene, const std::string& path);
Scene loadSceneJson(const std::string& path, const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
