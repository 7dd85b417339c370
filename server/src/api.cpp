#include "apm/server/api.hpp"

#include <chrono>
#include <stdexcept>

#include "apm/server/api_error.hpp"
#include "apm/server/request_json.hpp"
#include "api_shared.hpp"
#include "defaults_routes.hpp"
#include "embedded_schemas.hpp"
#include "episode_routes.hpp"
#include "render_routes.hpp"
#include "scene_preview_routes.hpp"
#include "sweep_routes.hpp"

namespace apm::server {
namespace {

nlohmann::json errorSchema() {
  return {{"type", "object"},
          {"required", {"error"}},
          {"properties",
           {{"error",
             {{"type", "object"},
              {"required", {"code", "message"}},
              {"properties",
               {{"code", {{"type", "string"}}},
                {"message", {{"type", "string"}}},
                {"field", {{"type", "string"}}}}}}}}}};
}

nlohmann::json sceneSchema() {
  return {{"type", "object"},
          {"required", {"id", "kind", "seed", "scene"}},
          {"properties",
           {{"id", {{"type", "string"}}},
            {"kind", {{"type", "string"}, {"enum", {"simple", "complex", "complex_hard", "complex_occluded"}}}},
            {"seed", {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxSeed}}},
            {"scene",
             {{"type", "object"},
              {"description", "the scene file format: table, objects with poses, obstacles, "
                              "target_index, target_rough_box, robot_start"}}}}}};
}

nlohmann::json healthSchema() {
  return {{"type", "object"},
          {"required", {"status", "version", "commit", "uptime_s"}},
          {"properties",
           {{"status", {{"type", "string"}, {"enum", {"ok"}}}},
            {"version", {{"type", "string"}}},
            {"commit", {{"type", "string"}}},
            {"uptime_s", {{"type", "number"}}},
            {"database",
             {{"type", "object"},
              {"description", "the server's database file and how many writes failed"},
              {"properties",
               {{"path", {{"type", "string"}}}, {"write_errors", {{"type", "integer"}}}}}}}}}};
}

nlohmann::json countSchema() { return {{"type", "integer"}, {"minimum", 0}}; }

// The answers built around the shared views (schema/, embedded by sharedSchemaComponents()).
void addViewSchemas(nlohmann::json& schemas) {
  schemas["EpisodeWithSnapshot"] = {
      {"allOf", {schemaRef("EpisodeView"), {{"required", {"last_snapshot"}}}}}};
  schemas["EpisodeList"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"total", "offset", "episodes"}},
      {"properties",
       {{"total", countSchema()},
        {"offset", countSchema()},
        {"episodes", {{"type", "array"}, {"items", schemaRef("EpisodeView")}}}}}};
  schemas["SweepView"] = {{"$ref", "#/components/schemas/WsServerMessage/$defs/sweep_view"}};
  schemas["SweepList"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"sweeps"}},
      {"properties", {{"sweeps", {{"type", "array"}, {"items", schemaRef("SweepView")}}}}}};
  const nlohmann::json rate{{"type", "object"},
                            {"description", "a rate with its 95% interval"}};
  schemas["SweepResults"] = {
      {"type", "object"},
      {"required", {"episodes", "planned", "cells"}},
      {"properties",
       {{"episodes", {{"type", "integer"}, {"minimum", 0}, {"description", "episodes stored"}}},
        {"planned", countSchema()},
        {"cells",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"scene_kind", "cell", "policy", "n", "success", "abort", "grasp_failure",
                          "outcomes"}},
            {"properties",
             {{"scene_kind", schemaRef("EpisodeView/$defs/scene_kind")},
              {"cell", {{"type", "string"}}},
              {"policy", {{"type", "string"}}},
              {"n", countSchema()},
              {"success", rate},
              {"abort", rate},
              {"grasp_failure", rate},
              {"outcomes", {{"type", "object"}, {"additionalProperties", countSchema()}}}}}}}}}}}};
  schemas["StopAll"] = {{"type", "object"},
                        {"additionalProperties", false},
                        {"required", {"stopped", "sweeps_stopped"}},
                        {"properties",
                         {{"stopped", countSchema()}, {"sweeps_stopped", countSchema()}}}};
}

nlohmann::json componentSchemas() {
  nlohmann::json schemas = sharedSchemaComponents();
  schemas["Error"] = errorSchema();
  schemas["Scene"] = sceneSchema();
  schemas["Health"] = healthSchema();
  addViewSchemas(schemas);
  return schemas;
}

// The two documents' own answers: enough to tell them apart, their full schemas being the specs'.
nlohmann::json documentResponseDoc(const char* description, const char* version_field) {
  return jsonSchemaResponseDoc(description, {{"type", "object"},
                                             {"required", {version_field, "info"}},
                                             {"properties", {{version_field, {{"type", "string"}}}}}});
}

// What the server answers before any route is reached (http_session.hpp, site_policy.hpp):
// documented on every operation, without replacing a route's own description of a status.
void addServerWideResponses(nlohmann::json& paths) {
  const auto add = [](nlohmann::json& responses, const char* status, const char* description) {
    if (!responses.contains(status)) responses[status] = errorResponseDoc(description);
  };
  for (auto& [path, methods] : paths.items())
    for (auto& [method, op] : methods.items()) {
      const bool open = path == "/api/health";
      op["security"] = open ? nlohmann::json::array()
                            : nlohmann::json::array({{{"bearer", nlohmann::json::array()}}});
      nlohmann::json& r = op["responses"];
      add(r, "400", "malformed request: Host missing or given twice, a path with a NUL, an "
                    "encoded separator (%2F, %5C) or bytes that are not UTF-8");
      if (!open) add(r, "401", "a token is set and the request lacks it");
      if (method != "get") add(r, "403", "a state change from a foreign Origin");
      if (op.contains("requestBody")) {
        add(r, "413", "the body is larger than 1 MiB");
        add(r, "415", "the body is not sent as application/json");
      }
      add(r, "421", "the Host is not this server's (--allowed-hosts names others)");
      add(r, "503", "the server has as many connections open as it takes; try again");
    }
}

}  // namespace

nlohmann::json openApiDocument(const ApiInfo& info) {
  nlohmann::json paths;
  paths["/api/health"]["get"] = {
      {"summary", "Liveness: the server's version, commit and uptime"},
      {"responses", {{"200", jsonResponseDoc("the server is up", "#/components/schemas/Health")}}}};
  paths["/api/openapi.json"]["get"] = {
      {"summary", "This document"},
      {"responses", {{"200", documentResponseDoc("the OpenAPI 3.1 document", "openapi")}}}};
  paths["/api/asyncapi.json"]["get"] = {
      {"summary", "The WebSocket /ws: what a client sends and every message the server pushes"},
      {"responses", {{"200", documentResponseDoc("the AsyncAPI 2.6 document", "asyncapi")}}}};
  paths["/api/scenes"]["post"] = {
      {"summary", "Generate a scene of the internal simulator from its kind and seed"},
      {"security", nlohmann::json::array({{{"bearer", nlohmann::json::array()}}})},
      {"requestBody",
       {{"required", true},
        {"content",
         {{"application/json",
           {{"schema",
             {{"type", "object"},
              {"required", {"kind", "seed"}},
              {"additionalProperties", false},
              {"properties",
               {{"kind", {{"type", "string"}, {"enum", {"simple", "complex", "complex_hard", "complex_occluded"}}}},
                {"seed", {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxSeed}}}}}}}}}}}}},
      {"responses",
       {{"201", jsonResponseDoc("the scene, with its id", "#/components/schemas/Scene")},
        {"400", errorResponseDoc("malformed body, unknown field or wrong type")},
        {"401", errorResponseDoc("a token is set and the request lacks it")},
        {"413", errorResponseDoc("body too large")},
        {"422", errorResponseDoc("kind unknown or seed out of range")},
        {"429", errorResponseDoc("the server holds too many scenes")}}}};
  paths["/api/scenes/{id}"]["get"] = {
      {"summary", "A scene created earlier"},
      {"parameters", idPathParameterDoc()},
      {"responses",
       {{"200", jsonResponseDoc("the scene", "#/components/schemas/Scene")},
        {"404", errorResponseDoc("no scene with that id")}}}};
  documentScenePreviewRoutes(paths);
  documentDefaultsRoutes(paths);
  documentEpisodeRoutes(paths);
  documentSweepRoutes(paths);
  documentRenderRoutes(paths);
  paths["/api/stop"]["post"] = {
      {"summary", "Halt every active episode and every queued or running sweep at once"},
      {"security", nlohmann::json::array({{{"bearer", nlohmann::json::array()}}})},
      {"responses",
       {{"200", jsonResponseDoc("how many episodes and sweeps were halted", "#/components/schemas/StopAll")},
        {"401", errorResponseDoc("a token is set and the request lacks it")}}}};
  addServerWideResponses(paths);
  return {{"openapi", "3.1.0"},
          {"info",
           {{"title", "actpermoma planning server"},
            {"version", info.version},
            {"description",
             "Active perception for mobile manipulation (ActPerMoMa) over REST. Errors are JSON: "
             "{\"error\": {\"code\", \"message\", \"field\"?}}. Every request must name "
             "this server in its Host (421 otherwise); a state change or a WebSocket from a "
             "browser must come from the server's own Origin or a trusted one (403); a body is "
             "sent as application/json (415). With a token every route but /api/health needs it: "
             "'Authorization: Bearer <token>', or ?access_token=<token> on a GET. The episode "
             "view, the step snapshot and the WebSocket messages are the repository's schema/ "
             "files (components EpisodeView, StepSnapshot, WsServerMessage). Live state over the "
             "WebSocket /ws, described by the AsyncAPI document GET /api/asyncapi.json: subscribe "
             "to episode:<id>, episodes, sweep:<id> or render:<id>:<view>; the server pushes "
             "steps, episode events, sweep progress and rendered frames."}}},
          {"x-asyncapi", "/api/asyncapi.json"},
          {"paths", paths},
          {"components",
           {{"schemas", componentSchemas()},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

std::shared_ptr<Router> makeApiRouter(const ApiContext& context) {
  if (!context.scenes) throw std::invalid_argument("makeApiRouter: no scene registry");
  if (!context.episodes) throw std::invalid_argument("makeApiRouter: no episode manager");
  const ApiInfo& info = context.info;
  auto router = std::make_shared<Router>();
  const auto started = std::chrono::steady_clock::now();
  const std::shared_ptr<ServerStore> store = context.store;
  router->add("GET", "/api/health", [info, started, store](const Request&) {
    const double uptime_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    nlohmann::json health{
        {"status", "ok"}, {"version", info.version}, {"commit", info.commit}, {"uptime_s", uptime_s}};
    if (store)
      health["database"] = {{"path", store->path().string()}, {"write_errors", store->writeErrors()}};
    return jsonReply(200, health);
  }, Access::Open);  // a liveness probe carries no token
  const std::string document = openApiDocument(info).dump(1);
  router->add("GET", "/api/openapi.json", [document](const Request&) {
    return Response{200, "application/json", document};
  });
  const std::string async_document = asyncApiDocument(info).dump(1);
  router->add("GET", "/api/asyncapi.json", [async_document](const Request&) {
    return Response{200, "application/json", async_document};
  });
  const std::shared_ptr<SceneRegistry> scenes = context.scenes;
  router->add(
      "POST", "/api/scenes",
      [scenes](const Request& r) {
        const nlohmann::json body = parseBodyObject(r.body, {"kind", "seed"});
        const std::string kind = requiredString(body, "kind");
        const auto seed = static_cast<std::uint64_t>(requiredInteger(body, "seed", 0, kMaxSeed));
        return jsonReply(201, scenes->create(kind, seed).toJson());
      });
  router->add("GET", "/api/scenes/{id}", [scenes](const Request& r) {
    const auto record = scenes->find(r.params.at("id"));
    if (!record) throw ApiError(404, "not_found", "no scene '" + r.params.at("id") + "'", "id");
    return jsonReply(200, record->toJson());
  });
  addScenePreviewRoutes(*router, scenes, context.preview);
  addDefaultsRoutes(*router, context);
  addEpisodeRoutes(*router, context);
  addSweepRoutes(*router, context.sweeps);
  addRenderRoutes(*router, context.episodes, context.renderer);
  const auto episodes = context.episodes;
  const auto sweeps = context.sweeps;
  router->add(
      "POST", "/api/stop",
      [episodes, sweeps](const Request&) {
        const std::size_t sweeps_stopped = sweeps ? sweeps->stopAll() : 0;
        return jsonReply(200, {{"stopped", episodes->stopAll()}, {"sweeps_stopped", sweeps_stopped}});
      });
  return router;
}

}  // namespace apm::server
