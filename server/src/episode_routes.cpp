#include "episode_routes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "apm/server/api_error.hpp"
#include "apm/server/request_json.hpp"
#include "apm/server/utf8.hpp"
#include "api_shared.hpp"

namespace apm::server {
namespace {

// The scene an episode runs on: an existing one by id, or {kind, seed} generated now (its id
// empty: it is stored only once the episode is accepted).
SceneRecord sceneOf(const nlohmann::json& body, const SceneRegistry& scenes) {
  const bool by_id = body.contains("scene_id");
  if (by_id == body.contains("scene"))
    throw ApiError(400, "bad_request", "give exactly one of scene_id and scene", "scene");
  if (by_id) {
    const std::string id = requiredString(body, "scene_id");
    auto record = scenes.find(id);
    if (!record) throw ApiError(404, "not_found", "no scene '" + echoText(id) + "'", "scene_id");
    return *record;
  }
  const nlohmann::json& scene = body["scene"];
  if (!scene.is_object()) throw ApiError(400, "bad_request", "scene must be an object", "scene");
  for (const auto& [key, value] : scene.items())
    if (key != "kind" && key != "seed")
      throw ApiError(400, "bad_request", "unknown field 'scene." + echoText(key) + "'",
                     "scene." + echoText(key));
  return scenes.generate(requiredString(scene, "kind", "scene"),
                         static_cast<std::uint64_t>(requiredInteger(scene, "seed", 0, kMaxSeed, "scene")),
                         "scene.kind");
}

std::array<double, 3> point3(const nlohmann::json& target, const char* field) {
  const std::string name = std::string("target.") + field;
  const auto it = target.find(field);
  if (it == target.end()) throw ApiError(400, "bad_request", "missing field '" + name + "'", name);
  if (!it->is_array() || it->size() != 3)
    throw ApiError(400, "bad_request", name + " must be an array of 3 numbers (metres)", name);
  std::array<double, 3> p{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number())
      throw ApiError(400, "bad_request", name + " must be an array of 3 numbers (metres)", name);
    p[i] = (*it)[i].get<double>();
    if (!std::isfinite(p[i]) || std::abs(p[i]) > 100.0)
      throw ApiError(422, "out_of_range", name + " must be finite and within 100 m", name);
  }
  return p;
}

// {"min_m": [x, y, z], "max_m": [x, y, z]}: at most 1 m on a side, min below max.
TargetBox targetBoxOf(const nlohmann::json& target) {
  TargetBox box{point3(target, "min_m"), point3(target, "max_m")};
  for (std::size_t i = 0; i < 3; ++i) {
    const double side = box.max_m[i] - box.min_m[i];
    if (!(side > 0.0 && side <= 1.0))
      throw ApiError(422, "out_of_range", "target.max_m - target.min_m must be in (0, 1] m on every axis",
                     "target.max_m");
  }
  return box;
}

// A box {min_m, max_m}, or a point {point_m}: the backend picks the object either covers.
UserTarget targetOf(const nlohmann::json& target) {
  if (!target.is_object())
    throw ApiError(400, "bad_request", "target must be an object {min_m, max_m} or {point_m}",
                   "target");
  for (const auto& [key, value] : target.items())
    if (key != "min_m" && key != "max_m" && key != "point_m")
      throw ApiError(400, "bad_request", "unknown field 'target." + echoText(key) + "'",
                     "target." + echoText(key));
  if (!target.contains("point_m")) return targetBoxOf(target);
  if (target.contains("min_m") || target.contains("max_m"))
    throw ApiError(400, "bad_request", "give target as {min_m, max_m} or {point_m}, not both",
                   "target.point_m");
  return TargetPoint{point3(target, "point_m")};
}

// params and judge: objects the backend reads against its parameters (defaults()).
nlohmann::json overridesOf(const nlohmann::json& body, const char* field) {
  const auto it = body.find(field);
  if (it == body.end()) return nlohmann::json::object();
  if (!it->is_object())
    throw ApiError(400, "bad_request", std::string(field) + " must be an object", field);
  return *it;
}

std::optional<bool> optionalBoolean(const nlohmann::json& body, const char* field) {
  const auto it = body.find(field);
  if (it == body.end()) return std::nullopt;
  if (!it->is_boolean())
    throw ApiError(400, "bad_request", std::string(field) + " must be a boolean", field);
  return it->get<bool>();
}

std::optional<std::string> optionalString(const nlohmann::json& body, const char* field) {
  if (!body.contains(field)) return std::nullopt;
  return requiredString(body, field);
}

// The preset and the overrides of its setup, type-checked here; the backend knows their names
// (422 naming the field), so another backend may offer other presets.
void readSetup(const nlohmann::json& body, EpisodeRequest& request) {
  if (auto preset = optionalString(body, "preset")) request.preset = std::move(*preset);
  request.grasp_rule = optionalString(body, "grasp_rule");
  request.baseline_arms = optionalString(body, "baseline_arms");
  request.exec_check = optionalBoolean(body, "exec_check");
}

Response createEpisode(const Request& r, const ApiContext& c) {
  const nlohmann::json body = parseBodyObject(
      r.body, {"scene_id", "scene", "policy", "criterion", "preset", "grasp_rule", "baseline_arms",
               "exec_check", "seed", "manual", "target", "params", "judge"});
  const SceneRecord scene = sceneOf(body, *c.scenes);
  EpisodeRequest request;
  request.scene = scene.scene;
  request.seed = scene.seed;
  if (body.contains("policy")) request.policy = requiredString(body, "policy");
  const auto policies = c.episodes->backend().policies();
  if (std::find(policies.begin(), policies.end(), request.policy) == policies.end())
    throw ApiError(422, "out_of_range", "unknown policy '" + echoText(request.policy) + "'", "policy");
  if (body.contains("criterion")) request.criterion = requiredString(body, "criterion");
  if (request.criterion != "reference" && request.criterion != "physical")
    throw ApiError(422, "out_of_range", "criterion must be reference or physical", "criterion");
  readSetup(body, request);
  if (body.contains("seed"))
    request.seed = static_cast<std::uint64_t>(requiredInteger(body, "seed", 0, kMaxSeed));
  if (body.contains("target")) request.target = targetOf(body["target"]);
  request.params = overridesOf(body, "params");
  request.judge = overridesOf(body, "judge");
  const bool manual = optionalBoolean(body, "manual").value_or(false);
  nlohmann::json labels{{"policy", request.policy}, {"criterion", request.criterion},
                        {"preset", request.preset}, {"scene_id", scene.id},
                        {"scene_kind", scene.kind}, {"scene_seed", scene.seed},
                        {"seed", request.seed}};
  if (request.target) labels["target"] = body["target"];  // as given, checked by targetOf
  // A scene made for this request is stored once the episode is accepted, not before.
  const auto admit = [&scene, &c](nlohmann::json& accepted) {
    if (scene.id.empty()) accepted["scene_id"] = c.scenes->add(scene).id;
  };
  return jsonReply(201, c.episodes->create(request, std::move(labels), manual, admit));
}

}  // namespace

void addEpisodeRoutes(Router& router, const ApiContext& context) {
  const ApiContext c = context;
  const auto& m = c.episodes;
  router.add("POST", "/api/episodes", [c](const Request& r) { return createEpisode(r, c); });
  router.add("GET", "/api/episodes", [m](const Request& r) {
    const auto query = [&r](const char* name) {
      const auto it = r.query.find(name);
      return it == r.query.end() ? std::string() : it->second;
    };
    const EpisodeFilter filter{query("status"), query("policy"), query("scene_kind"), query("outcome")};
    return jsonReply(200, m->list(filter, static_cast<std::size_t>(queryInteger(r, "offset", 0, 0, 1'000'000)),
                             static_cast<std::size_t>(queryInteger(r, "limit", 50, 0, 500))));
  });
  router.add("GET", "/api/episodes/{id}",
             [m](const Request& r) { return Response{200, "application/json", m->getText(r.params.at("id"))}; });
  router.add("GET", "/api/episodes/{id}/steps",
             [m](const Request& r) { return Response{200, "application/json", m->steps(r.params.at("id"))}; });
  router.add("POST", "/api/episodes/{id}/step",
             [m](const Request& r) { return jsonReply(200, m->step(r.params.at("id"))); });
  router.add("POST", "/api/episodes/{id}/stop",
             [m](const Request& r) { return jsonReply(200, m->stop(r.params.at("id"))); });
  router.add(
      "DELETE", "/api/episodes/{id}",
      [m](const Request& r) {
        m->remove(r.params.at("id"));
        return Response{204, "application/json", ""};
      });
}

namespace {

nlohmann::json point3Doc() {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};
}

nlohmann::json targetDoc() {
  nlohmann::json t{{"type", "object"}, {"additionalProperties", false}};
  t["description"] =
      "the user's pick (world, metres) instead of the scene's rough target: a box {min_m, max_m}, "
      "whose covered object becomes the target, or a point {point_m}: the object whose bounds "
      "hold it (or the nearest within 0.3 m) becomes the target, with a rough box around it";
  t["properties"] = {{"min_m", point3Doc()}, {"max_m", point3Doc()}, {"point_m", point3Doc()}};
  return t;
}

// The preset and its setup's overrides, beside criterion (GET /api/defaults lists the presets'
// setups per scene kind).
void addSetupDoc(nlohmann::json& p) {
  p["preset"] = {{"type", "string"},
                 {"enum", {"reference", "robot"}},
                 {"default", EpisodeRequest{}.preset},
                 {"description", "how the episode is set up: robot, what serves a real robot (both "
                                 "arms ranked by the reachability map, the executability check on, "
                                 "top grasps dropped inside the detector), or reference, the "
                                 "authors' experiment (Tables I-II)"}};
  p["grasp_rule"] = {{"type", "string"},
                     {"enum", {"any", "side_only", "actpermoma_side_only"}},
                     {"description", "overrides the preset's grasp rule: which grasps the policies "
                                     "may take (side_only: none more than 45 deg below the "
                                     "horizontal)"}};
  p["baseline_arms"] = {{"type", "string"},
                        {"enum", {"reference", "ranked", "local_yaw"}},
                        {"description", "overrides how the baselines execute a grasp: the left arm "
                                        "at every yaw, the base's own first (reference), both arms "
                                        "ranked by the reachability map, or the left arm at the 6 "
                                        "yaws nearest the base's (local_yaw)"}};
  p["exec_check"] = {{"type", "boolean"},
                     {"description", "overrides whether ActPerMoMa checks executability in its "
                                     "utility"}};
}

nlohmann::json createEpisodeBodyDoc() {
  nlohmann::json p;
  p["scene_id"] = {{"type", "string"}};
  p["scene"] = {{"type", "object"},
                {"properties", {{"kind", {{"type", "string"}}}, {"seed", {{"type", "integer"}}}}}};
  p["policy"] = {{"type", "string"}, {"default", "actpermoma"}};
  p["criterion"] = {{"type", "string"}, {"enum", {"reference", "physical"}}};
  addSetupDoc(p);
  p["seed"] = {{"type", "integer"}, {"minimum", 0}};
  p["manual"] = {{"type", "boolean"}, {"default", false}};
  p["params"] = {{"type", "object"},
                 {"description", "overrides of the policy's parameters, nested as in its config "
                                 "JSON; GET /api/defaults lists each with its default and range"}};
  p["judge"] = {{"type", "object"},
                {"description", "overrides of the success judge's parameters, as GET "
                                "/api/defaults lists them"}};
  p["target"] = targetDoc();
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", p}};
}

}  // namespace

namespace {

nlohmann::json listParametersDoc() {
  nlohmann::json params = nlohmann::json::array();
  const auto text = [&params](const char* name, const char* description) {
    params.push_back({{"name", name}, {"in", "query"}, {"description", description},
                      {"schema", {{"type", "string"}}}});
  };
  text("status", "queued, running, paused, finished, stopped or error");
  text("policy", "the policy's name");
  text("scene_kind", "simple, complex, complex_hard or complex_occluded");
  text("outcome", "the episode's outcome: success, abort, collided, ...");
  params.push_back({{"name", "offset"}, {"in", "query"},
                    {"schema", {{"type", "integer"}, {"minimum", 0}, {"default", 0}}}});
  params.push_back({{"name", "limit"}, {"in", "query"},
                    {"schema", {{"type", "integer"}, {"minimum", 0}, {"maximum", 500}, {"default", 50}}}});
  return params;
}

}  // namespace

void documentEpisodeRoutes(nlohmann::json& paths) {
  // schema/episode_view.schema.json, embedded in the document's components.
  const nlohmann::json episode = jsonResponseDoc("the episode", "#/components/schemas/EpisodeView");
  const nlohmann::json id_param = idPathParameterDoc();
  const nlohmann::json bearer = nlohmann::json::array({{{"bearer", nlohmann::json::array()}}});
  paths["/api/episodes"]["post"] = {
      {"summary", "Start an episode on a scene (scene_id, or scene {kind, seed}) with a preset "
                  "(default robot); manual waits for steps"},
      {"security", bearer},
      {"requestBody",
       {{"required", true},
        {"content", {{"application/json", {{"schema", createEpisodeBodyDoc()}}}}}}},
      {"responses",
       {{"201", episode},
        {"400", errorResponseDoc("malformed body, unknown field (params and judge included) or wrong "
                                 "type")},
        {"401", errorResponseDoc("a token is set and the request lacks it")},
        {"404", errorResponseDoc("no such scene_id")},
        {"422", errorResponseDoc("unknown policy, criterion, preset, grasp_rule or baseline_arms; "
                                 "seed, target, params or judge out of range; no object at the "
                                 "target")},
        {"429", errorResponseDoc("too many active episodes")}}}};
  paths["/api/episodes"]["get"] = {
      {"summary", "Episodes, newest first, filtered by status, policy, scene kind and outcome, paged"},
      {"parameters", listParametersDoc()},
      {"responses",
       {{"200", jsonResponseDoc("one page of episodes (without their last snapshots) and how many "
                                "match", "#/components/schemas/EpisodeList")},
        {"400", errorResponseDoc("offset or limit not an integer")},
        {"422", errorResponseDoc("offset or limit out of range")}}}};
  paths["/api/episodes/{id}"]["get"] = {
      {"summary", "One episode with its last snapshot"},
      {"parameters", id_param},
      {"responses",
       {{"200", jsonResponseDoc("the episode with its last snapshot (null before the first step)",
                                "#/components/schemas/EpisodeWithSnapshot")},
        {"404", errorResponseDoc("no such episode")}}}};
  paths["/api/episodes/{id}"]["delete"] = {
      {"summary", "Forget an ended episode"},
      {"security", bearer},
      {"parameters", id_param},
      {"responses",
       {{"204", {{"description", "forgotten; no body"}}},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("still active")}}}};
  paths["/api/episodes/{id}/steps"]["get"] = {
      {"summary", "Every step's snapshot so far (the episode log's schema)"},
      {"parameters", id_param},
      {"responses",
       {{"200", jsonSchemaResponseDoc("the snapshots, in step order",
                                      {{"type", "array"}, {"items", schemaRef("StepSnapshot")}})},
        {"404", errorResponseDoc("no such episode")}}}};
  paths["/api/episodes/{id}/step"]["post"] = {
      {"summary", "One planning step of a manual episode"},
      {"security", bearer},
      {"parameters", id_param},
      {"responses",
       {{"200", episode},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("not manual, ended, or stepping")}}}};
  paths["/api/episodes/{id}/stop"]["post"] = {
      {"summary", "Halt an episode (the robot stops; the episode ends before its next command)"},
      {"security", bearer},
      {"parameters", id_param},
      {"responses",
       {{"200", episode},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("already ended")}}}};
}

}  // namespace apm::server
