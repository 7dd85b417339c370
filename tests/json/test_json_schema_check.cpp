// The tests' JSON Schema checker: on the project's snapshot schema, a renamed key, a missing
// required key, a wrong type and a value outside an enum each fail with the JSON path named;
// on small schemas of its own, integer against number, null, minimum, oneOf (none or two
// matching), $ref within a file and into another; a keyword outside the subset or a $ref that
// leads nowhere is a schema error; the project's schema files use the subset only.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../experiments/temp_dir.hpp"
#include "../support/json_schema_check.hpp"

namespace apm::test {
namespace {

nlohmann::json pose() {
  return {{"position_m", {0.5, 1.0, 1.2}}, {"orientation_wxyz", {1.0, 0.0, 0.0, 0.0}}};
}

nlohmann::json base() { return {{"x_m", 0.1}, {"y_m", 0.2}, {"yaw_rad", 0.3}}; }

// A snapshot as io/src/snapshot_json.cpp writes one: a goal, a path with a view, a grasp.
nlohmann::json snapshot() {
  const nlohmann::json goal{{"index", 0}, {"azimuth_rad", 0.0}, {"pose", base()}, {"status", "Feasible"},
                            {"path_status", "Solved"}};
  const nlohmann::json view{{"T_W_C", pose()}, {"ig", 12.0}, {"dist_m", 0.8}, {"position_index", 0}};
  const nlohmann::json path{{"goal_index", 0},   {"points_m", {{0.0, 0.0}, {0.08, 0.0}}},
                            {"length_m", 0.08},  {"views", {view}},
                            {"j_ig", 12.0},      {"j_exec", 0.0},
                            {"utility", 2.4},    {"best_grasp_index", -1},
                            {"best_reach", 0.0}, {"turn_direction", 1}};
  const nlohmann::json grasp{{"T_W_G", pose()}, {"quality", 0.9}, {"width_m", 0.04}, {"stable", true},
                             {"best_reach", 0.3}};
  return {{"step_index", 0},
          {"base", base()},
          {"T_W_C", pose()},
          {"mode", "explore"},
          {"covered_azimuth_rad", 0.0},
          {"goals", {goal}},
          {"paths", {path}},
          {"chosen_path", 0},
          {"grasps", {grasp}},
          {"decision", {{"kind", "Move"}, {"next_base", base()}, {"look_at_m", {0.5, 1.0, 0.6}}}},
          {"timings_ms",
           {{"integrate", 3.0},
            {"detect", 2.0},
            {"goals", 0.1},
            {"astar", 0.5},
            {"ig", 4.0},
            {"reach", 0.0},
            {"exec_check", 0.0},
            {"total", 9.6}}}};
}

std::vector<std::string> snapshotErrors(const nlohmann::json& s) {
  return projectSchemas().errors(s, "step_snapshot.schema.json");
}

bool has(const std::vector<std::string>& errors, const std::string& text) {
  for (const std::string& e : errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

TEST(JsonSchemaCheck, AWrittenSnapshotIsValid) {
  EXPECT_EQ(joined(snapshotErrors(snapshot())), "");
  nlohmann::json grasp = snapshot();
  grasp["decision"]["kind"] = "Grasp";
  grasp["decision"]["grasp"] = {{"T_W_G", pose()}, {"quality", 0.9}, {"width_m", 0.04}};
  grasp["decision"]["grasp_index"] = 0;
  EXPECT_EQ(joined(snapshotErrors(grasp)), "");
}

TEST(JsonSchemaCheck, ARenamedKeyFailsNamingBothPaths) {
  nlohmann::json s = snapshot();
  s["decision"]["next_base_W"] = s["decision"]["next_base"];
  s["decision"].erase("next_base");
  const auto errors = snapshotErrors(s);
  EXPECT_TRUE(has(errors, "$.decision.next_base_W: not in the schema")) << joined(errors);
  EXPECT_TRUE(has(errors, "$.decision: missing required 'next_base'")) << joined(errors);
  EXPECT_EQ(errors.size(), 2u) << joined(errors);
}

TEST(JsonSchemaCheck, AMissingRequiredKeyFailsNamingItsObject) {
  nlohmann::json s = snapshot();
  s["paths"][0]["views"][0].erase("ig");
  const auto errors = snapshotErrors(s);
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0], "$.paths[0].views[0]: missing required 'ig'");
  nlohmann::json top = snapshot();
  top.erase("timings_ms");
  EXPECT_EQ(joined(snapshotErrors(top)), "$: missing required 'timings_ms'\n");
}

TEST(JsonSchemaCheck, AWrongTypeFailsNamingThePath) {
  nlohmann::json s = snapshot();
  s["grasps"][0]["stable"] = "yes";
  s["paths"][0]["views"][0]["position_index"] = 1.0;  // a double where C++ writes an integer
  s["base"] = nullptr;
  const auto errors = snapshotErrors(s);
  EXPECT_TRUE(has(errors, "$.grasps[0].stable: is string, expected boolean")) << joined(errors);
  EXPECT_TRUE(has(errors, "$.paths[0].views[0].position_index: is number, expected integer")) << joined(errors);
  EXPECT_TRUE(has(errors, "$.base: is null, expected object")) << joined(errors);
  EXPECT_EQ(errors.size(), 3u) << joined(errors);
}

TEST(JsonSchemaCheck, AValueOutsideAnEnumFailsNamingThePath) {
  nlohmann::json s = snapshot();
  s["goals"][0]["path_status"] = "solved";
  s["mode"] = "wander";
  const auto errors = snapshotErrors(s);
  EXPECT_TRUE(has(errors, "$.goals[0].path_status: \"solved\" is not one of [Solved, StartBlocked"))
      << joined(errors);
  EXPECT_TRUE(has(errors, "$.mode: \"wander\" is not one of [explore, grasp]")) << joined(errors);
  EXPECT_EQ(errors.size(), 2u) << joined(errors);
}

TEST(JsonSchemaCheck, AValueBelowItsMinimumFails) {
  nlohmann::json s = snapshot();
  s["chosen_path"] = -2;
  EXPECT_EQ(joined(snapshotErrors(s)), "$.chosen_path: -2 is below the minimum -1\n");
}

// Small schemas of its own, in a temporary folder.
struct Folder {
  void write(const std::string& name, const nlohmann::json& schema) const {
    std::ofstream(dir / name) << schema.dump(1);
  }
  TempDir dir;
};

TEST(JsonSchemaCheck, IntegerNumberAndNullTypes) {
  Folder f;
  f.write("t.json", {{"type", "object"},
                     {"properties",
                      {{"n", {{"type", "integer"}}},
                       {"x", {{"type", "number"}}},
                       {"maybe", {{"type", {"number", "null"}}}}}}});
  JsonSchemas s(f.dir.path());
  EXPECT_TRUE(s.errors(nlohmann::json::parse(R"({"n": 3, "x": 3, "maybe": null})"), "t.json").empty());
  EXPECT_TRUE(s.errors(nlohmann::json::parse(R"({"n": -3, "x": 2.5, "maybe": 1.5})"), "t.json").empty());
  EXPECT_EQ(joined(s.errors(nlohmann::json::parse(R"({"n": 3.0})"), "t.json")), "$.n: is number, expected integer\n");
  EXPECT_EQ(joined(s.errors(nlohmann::json::parse(R"({"maybe": "x"})"), "t.json")),
            "$.maybe: is string, expected number, null\n");
  EXPECT_EQ(joined(s.errors(nlohmann::json::parse("[]"), "t.json")), "$: is array, expected object\n");
}

TEST(JsonSchemaCheck, OneOfWantsExactlyOneMatchAndTellsTheClosestFailure) {
  Folder f;
  const nlohmann::json a{{"type", "object"},
                         {"additionalProperties", false},
                         {"required", {"type", "a"}},
                         {"properties", {{"type", {{"enum", {"a"}}}}, {"a", {{"type", "integer"}}}}}};
  const nlohmann::json b{{"type", "object"},
                         {"additionalProperties", false},
                         {"required", {"type"}},
                         {"properties", {{"type", {{"enum", {"b"}}}}}}};
  f.write("m.json", {{"oneOf", {{{"$ref", "#/$defs/a"}}, {{"$ref", "#/$defs/b"}}}}, {"$defs", {{"a", a}, {"b", b}}}});
  f.write("twice.json", {{"oneOf", {{{"type", "number"}}, {{"type", "integer"}}}}});
  JsonSchemas s(f.dir.path());
  EXPECT_TRUE(s.errors(nlohmann::json::parse(R"({"type": "a", "a": 1})"), "m.json").empty());
  EXPECT_TRUE(s.errors(nlohmann::json::parse(R"({"type": "b"})"), "m.json").empty());
  const auto none = s.errors(nlohmann::json::parse(R"({"type": "a", "a": "one"})"), "m.json");
  ASSERT_EQ(none.size(), 2u) << joined(none);
  EXPECT_EQ(none[0], "$: matches none of the 2 alternatives (oneOf); the closest fails with:");
  EXPECT_EQ(none[1], "$.a: is string, expected integer");
  EXPECT_EQ(joined(s.errors(2, "twice.json")), "$: matches 2 alternatives (oneOf wants one)\n");
  EXPECT_TRUE(s.errors(2.5, "twice.json").empty());
}

TEST(JsonSchemaCheck, RefsReachIntoOtherFilesAndTheirOwnDefs) {
  Folder f;
  f.write("inner.json", {{"type", "object"},
                         {"required", {"k"}},
                         {"properties", {{"k", {{"$ref", "#/$defs/kind"}}}}},
                         {"$defs", {{"kind", {{"type", "string"}, {"enum", {"x", "y"}}}}}}});
  f.write("outer.json", {{"type", "object"},
                         {"properties",
                          {{"whole", {{"$ref", "inner.json"}}},
                           {"part", {{"$ref", "inner.json#/$defs/kind"}}},
                           {"list", {{"type", "array"}, {"items", {{"$ref", "inner.json"}}}}}}}});
  JsonSchemas s(f.dir.path());
  EXPECT_TRUE(s.errors(nlohmann::json::parse(R"({"whole": {"k": "x"}, "part": "y", "list": [{"k": "y"}]})"),
                       "outer.json").empty());
  const auto errors =
      s.errors(nlohmann::json::parse(R"({"whole": {"k": "z"}, "part": 1, "list": [{"k": "x"}, {}]})"), "outer.json");
  EXPECT_TRUE(has(errors, "$.whole.k: \"z\" is not one of [x, y]")) << joined(errors);
  EXPECT_TRUE(has(errors, "$.part: is integer, expected string")) << joined(errors);
  EXPECT_TRUE(has(errors, "$.list[1]: missing required 'k'")) << joined(errors);
  EXPECT_EQ(errors.size(), 3u) << joined(errors);
}

TEST(JsonSchemaCheck, AKeywordOutsideTheSubsetOrARefToNowhereIsASchemaError) {
  Folder f;
  f.write("pattern.json", {{"type", "string"}, {"pattern", "^a"}});
  f.write("nowhere.json", {{"$ref", "#/$defs/missing"}});
  f.write("other.json", {{"$ref", "absent.json"}});
  JsonSchemas s(f.dir.path());
  EXPECT_THROW((void)s.errors("abc", "pattern.json"), std::invalid_argument);
  EXPECT_THROW(s.checkSchema("pattern.json"), std::invalid_argument);
  EXPECT_THROW((void)s.errors(1, "nowhere.json"), std::invalid_argument);
  EXPECT_THROW(s.checkSchema("other.json"), std::invalid_argument);
  EXPECT_THROW((void)s.errors(1, "../pattern.json"), std::invalid_argument);
}

TEST(JsonSchemaCheck, TheProjectsSchemaFilesUseTheSubsetAndTheirRefsResolve) {
  for (const char* file : {"step_snapshot.schema.json", "episode_view.schema.json", "ws_messages.schema.json"})
    EXPECT_NO_THROW(projectSchemas().checkSchema(file)) << file;
}

}  // namespace
}  // namespace apm::test
