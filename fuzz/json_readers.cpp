#include "json_readers.hpp"

#include <cstdint>

#include "apm/io/config_json.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/io/vgn_detector_config_json.hpp"
#include "apm/json/parse.hpp"
#include "apm/server/request_json.hpp"

namespace apm::fuzz {
namespace {

// An io/ reader: the document, parsed as a config file is, into a default config.
template <class Config>
void readConfig(const std::string& text) {
  const nlohmann::json j = apm::json::parse(text, "config");
  Config config;
  apm::io::fromJson(j, config);
}

template <class Config>
nlohmann::json defaultConfig() {
  return apm::io::toJson(Config{});
}

// POST /api/scenes' reading.
void readSceneBody(const std::string& text) {
  const nlohmann::json body = apm::server::parseBodyObject(text, {"kind", "seed"});
  (void)apm::server::requiredString(body, "kind");
  (void)apm::server::requiredInteger(body, "seed", 0, std::int64_t{1} << 53);
}

nlohmann::json sceneBody() { return {{"kind", "complex"}, {"seed", 7}}; }

// A nested object's fields, named by their path ("scene.seed").
void readNestedSceneBody(const std::string& text) {
  const nlohmann::json body = apm::server::parseBody(text);
  if (!body.is_object() || !body.contains("scene")) return;
  (void)apm::server::requiredString(body["scene"], "kind", "scene");
  (void)apm::server::requiredInteger(body["scene"], "seed", -5, 5, "scene");
}

nlohmann::json nestedSceneBody() { return {{"scene", sceneBody()}, {"policy", "naive"}}; }

template <class Config>
JsonReader configReader(const char* name) {
  return {name, readConfig<Config>, defaultConfig<Config>, false};
}

}  // namespace

const std::vector<JsonReader>& jsonReaders() {
  static const std::vector<JsonReader> all{
      configReader<core::ActPerMoMaConfig>("actpermoma_config"),
      configReader<core::BreyerPolicyConfig>("breyer_config"),
      configReader<core::NaivePolicyConfig>("naive_config"),
      configReader<core::RandomPolicyConfig>("random_config"),
      configReader<core::PathViewConfig>("path_view_config"),
      configReader<core::CameraConfig>("camera_config"),
      configReader<core::CameraIntrinsics>("camera_intrinsics"),
      configReader<core::TsdfVolume::Config>("tsdf_config"),
      configReader<core::NavigationMap::Config>("navigation_map_config"),
      configReader<core::VgnGraspDetectorConfig>("vgn_detector_config"),
      configReader<core::VgnNetworkConfig>("vgn_network_config"),
      configReader<core::VgnPostprocessConfig>("vgn_postprocess_config"),
      {"scene_body", readSceneBody, sceneBody, true},
      {"nested_scene_body", readNestedSceneBody, nestedSceneBody, true},
  };
  return all;
}

}  // namespace apm::fuzz
