#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <unistd.h>

#include "apm/json/json_error.hpp"
#include "apm/sim/scene_json.hpp"
#include "scene_test_util.hpp"

namespace {

using namespace apm::sim;
using nlohmann::json;

TEST(SceneJson, RoundTripsExactly) {
  for (const SceneKind kind : {SceneKind::Simple, SceneKind::Complex, SceneKind::ComplexHard,
                               SceneKind::ComplexOccluded})
    for (const Scene& s : test::scenesOf(kind)) {
      const std::string text = sceneToJsonText(s);
      const Scene back = sceneFromJsonText(text);
      ASSERT_TRUE(back == s) << "seed " << s.seed;
      ASSERT_EQ(sceneToJsonText(back), text);
      ASSERT_EQ(back.table.height_m, s.table.height_m);  // doubles bit-equal
      ASSERT_EQ(back.objects[0].pose.orientation.coeffs(), s.objects[0].pose.orientation.coeffs());
      ASSERT_TRUE(sceneFromJson(sceneToJson(s)) == s);
    }
  // Compact form, large seed.
  Scene s = test::scenesOf(SceneKind::Simple).front();
  s.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_TRUE(sceneFromJsonText(sceneToJsonText(s, -1)) == s);
}

TEST(SceneJson, FileRoundTrip) {
  const Scene& s = test::scenesOf(SceneKind::Complex).front();
  const auto path = (std::filesystem::temp_directory_path() / ("apm_test_scene_" + std::to_string(::getpid()) + ".json")).string();
  saveSceneJson(s, path);
  EXPECT_TRUE(loadSceneJson(path) == s);
  std::filesystem::remove(path);
  EXPECT_THROW((void)loadSceneJson("/nonexistent/scene.json"), std::runtime_error);
}

// Applies edit to a valid scene's JSON and returns the parse error (empty if none).
std::string errorAfter(const std::function<void(json&)>& edit) {
  json j = sceneToJson(test::scenesOf(SceneKind::Complex).front());
  edit(j);
  try {
    (void)sceneFromJson(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expectError(const std::function<void(json&)>& edit, const std::string& expected_prefix) {
  const std::string err = errorAfter(edit);
  EXPECT_EQ(err.substr(0, expected_prefix.size()), expected_prefix) << "got: '" << err << "'";
}

TEST(SceneJson, RejectsBadFieldsNamingThePath) {
  EXPECT_EQ(errorAfter([](json&) {}), "");
  expectError([](json& j) { j["objects"][2]["pose"]["position_m"] = {1.0, 2.0}; },
              "scene.objects[2].pose.position_m: expected an array of 3 numbers");
  expectError([](json& j) { j["objects"][2]["pose"]["position_m"] = "here"; },
              "scene.objects[2].pose.position_m: expected an array of 3 numbers");
  expectError([](json& j) { j["objects"][1]["pose"]["position_m"][0] = std::nan(""); },
              "scene.objects[1].pose.position_m[0]: must be finite");
  expectError([](json& j) { j["table"].erase("height_m"); }, "scene.table.height_m: missing field");
  expectError([](json& j) { j["table"]["height_m"] = "tall"; }, "scene.table.height_m: expected a number");
  expectError([](json& j) { j["table"]["height_m"] = -0.75; }, "scene.table.height_m: must be positive");
  expectError([](json& j) { j["table"]["top_size_m"] = {-0.8, 0.8}; },
              "scene.table.top_size_m: sizes must be positive");
  expectError([](json& j) { j["obstacles"][0]["size_m"][2] = 0.0; },
              "scene.obstacles[0].size_m: sizes must be positive");
  expectError([](json& j) { j["kind"] = "medium"; }, "scene.kind: unknown scene kind 'medium'");
  expectError([](json& j) { j["kind"] = 3; }, "scene.kind: expected a string");
  expectError([](json& j) { j["objects"][1]["id"] = "999_teapot"; },
              "scene.objects[1].id: unknown object id '999_teapot'");
  expectError([](json& j) { j["objects"] = json::array(); }, "scene.objects: must not be empty");
  expectError([](json& j) { j["objects"] = json::object(); }, "scene.objects: expected an array");
  expectError([](json& j) { j["target_index"] = 6; }, "scene.target_index: 6 out of range [0, 6)");
  expectError([](json& j) { j["target_index"] = -1; }, "scene.target_index: -1 out of range");
  expectError([](json& j) { j["target_index"] = 1.5; }, "scene.target_index: expected an integer");
  expectError([](json& j) { j["target_index"] = 4; },  // the cracker box
              "scene.target_index: '003_cracker_box' may not be the target");
  expectError([](json& j) { j["seed"] = -3; }, "scene.seed: expected a non-negative integer");
  expectError([](json& j) { j["objects"][0]["pose"]["orientation_wxyz"] = {1.0, 1.0, 0.0, 0.0}; },
              "scene.objects[0].pose.orientation_wxyz: expected a unit quaternion");
  expectError([](json& j) { j["table"]["colour"] = "red"; }, "scene.table.colour: unknown field");
  expectError([](json& j) { j["robot_start"].erase("yaw_rad"); }, "scene.robot_start.yaw_rad: missing field");
  expectError([](json& j) { j["target_rough_box"]["min_m"] = j["target_rough_box"]["max_m"]; j["target_rough_box"]["max_m"][0] = -100.0; },
              "scene.target_rough_box: min_m must not exceed max_m");
  expectError([](json& j) { j["version"] = 2; }, "scene.version: unsupported version");
  expectError([](json& j) { j = json::array(); }, "scene: expected a JSON object");
}

// The error carries the field's path and its kind, for callers that answer without reading the
// message (the server's 400 and 422).
TEST(SceneJson, ErrorsAreJsonErrorsWithPathAndKind) {
  json j = sceneToJson(test::scenesOf(SceneKind::Complex).front());
  using Fault = std::pair<std::string, apm::json::ErrorKind>;
  const auto errorOf = [](const json& bad) -> Fault {
    try {
      (void)sceneFromJson(bad);
    } catch (const apm::json::JsonError& e) {
      return {e.field(), e.kind()};
    }
    return {"", apm::json::ErrorKind::Malformed};
  };
  json wrong_type = j;
  wrong_type["objects"][2]["pose"] = 3;
  EXPECT_EQ(errorOf(wrong_type), Fault("scene.objects[2].pose", apm::json::ErrorKind::WrongType));
  json unknown = j;
  unknown["obstacles"][0]["colour"] = "red";
  EXPECT_EQ(errorOf(unknown), Fault("scene.obstacles[0].colour", apm::json::ErrorKind::UnknownField));
  json missing = j;
  missing["table"].erase("yaw_rad");
  EXPECT_EQ(errorOf(missing), Fault("scene.table.yaw_rad", apm::json::ErrorKind::MissingField));
  json out_of_range = j;
  out_of_range["table"]["height_m"] = -1.0;
  EXPECT_EQ(errorOf(out_of_range), Fault("scene.table.height_m", apm::json::ErrorKind::OutOfRange));
}

TEST(SceneJson, SyntaxErrorIsInvalidArgument) {
  EXPECT_THROW((void)sceneFromJsonText("{\"kind\": "), std::invalid_argument);
  try {
    (void)sceneFromJsonText("{,}");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 7), "scene: ");
  }
}

}  // namespace
