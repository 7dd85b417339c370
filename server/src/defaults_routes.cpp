#include "defaults_routes.hpp"

#include <stdexcept>

#include "api_shared.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

// The backend's table (policies with their parameters, criteria, presets, judge) plus what the
// server itself decides: the request's defaults and the scene kinds.
nlohmann::json defaultsOf(const ApiContext& c) {
  nlohmann::json d = c.episodes->backend().defaults();
  const EpisodeRequest request;
  d["default_policy"] = request.policy;
  d["default_criterion"] = request.criterion;
  d["default_preset"] = request.preset;
  d["scene_kinds"] = c.scenes->source().kinds();
  return d;
}

nlohmann::json parameterSchema() {
  nlohmann::json p;
  p["path"] = {{"type", "string"}, {"description", "dotted, as nested in params or judge"}};
  p["type"] = {{"type", "string"}, {"enum", {"number", "integer", "boolean", "string"}}};
  p["default"] = nlohmann::json::object();
  p["min"] = {{"type", "number"}};
  p["max"] = {{"type", "number"}};
  p["min_exclusive"] = {{"type", "boolean"}};
  p["max_exclusive"] = {{"type", "boolean"}};
  p["values"] = {{"type", "array"}, {"description", "the allowed values, when listed"}};
  p["unit"] = {{"type", "string"}};
  p["description"] = {{"type", "string"}};
  const nlohmann::json by{{"type", "string"},
                          {"enum", {"episode", "server"}},
                          {"description", "episode: the episode itself refuses beyond it; server: "
                                          "the server's bound on what one episode may cost"}};
  p["min_by"] = by;
  p["max_by"] = by;
  return {{"type", "object"},
          {"required", {"path", "type", "default", "unit", "description"}},
          {"properties", p}};
}

nlohmann::json namedSchema() {
  return {{"type", "object"},
          {"required", {"name", "description"}},
          {"properties", {{"name", {{"type", "string"}}}, {"description", {{"type", "string"}}}}}};
}

// The presets with their setups, which preset episodes and sweeps default to, and the values a
// request may override a setup with.
void addPresetSchemas(nlohmann::json& p) {
  const nlohmann::json setup{
      {"type", "object"},
      {"description", "the episode's setup: grasp_rule, baseline_arms, exec_check, max_views, "
                      "top_grasps_dropped_in_detector, vgn_reference_postprocess"}};
  nlohmann::json preset = namedSchema();
  preset["required"].push_back("setups");
  preset["properties"]["setups"] = {{"type", "object"},
                                    {"description", "by scene kind: the preset's setup there"},
                                    {"additionalProperties", setup}};
  p["presets"] = {{"type", "array"}, {"items", preset}};
  p["default_preset"] = {{"type", "string"},
                         {"description", "what POST /api/episodes runs without a preset"}};
  p["default_sweep_presets"] = {{"type", "array"},
                                {"items", {{"type", "string"}}},
                                {"description", "what POST /api/sweeps runs without presets"}};
  p["grasp_rules"] = {{"type", "array"}, {"items", namedSchema()}};
  p["baseline_arms"] = {{"type", "array"}, {"items", namedSchema()}};
}

nlohmann::json defaultsSchema() {
  const nlohmann::json params{{"type", "array"}, {"items", parameterSchema()}};
  const nlohmann::json config{{"type", "object"},
                              {"description", "the full configuration as an episode runs it: every "
                                              "parameter with its default; any field may be "
                                              "overridden (the ranged ones are in params)"}};
  const nlohmann::json fixed{
      {"type", "array"},
      {"description", "settings that keep the same seed giving the same episode: not overridable"},
      {"items",
       {{"type", "object"},
        {"properties", {{"path", {{"type", "string"}}}, {"reason", {{"type", "string"}}}}}}}};
  nlohmann::json p;
  p["description"] = {{"type", "string"}, {"description", "the rules overrides follow"}};
  p["policies"] = {{"type", "object"},
                   {"description", "by policy name: {config, params, fixed}"},
                   {"additionalProperties",
                    {{"type", "object"},
                     {"properties", {{"config", config}, {"params", params}, {"fixed", fixed}}}}}};
  const nlohmann::json criterion{
      {"type", "object"},
      {"properties", {{"name", {{"type", "string"}}}, {"description", {{"type", "string"}}}}}};
  p["criteria"] = {{"type", "array"}, {"items", criterion}};
  const nlohmann::json detector{
      {"type", "object"},
      {"description", "a grasp detector params.detector may name; config: its params object "
                      "(params.vgn_detector for vgn) with its defaults"},
      {"properties",
       {{"name", {{"type", "string"}}}, {"description", {{"type", "string"}}}, {"config", config}}}};
  p["detectors"] = {{"type", "array"}, {"items", detector}};
  addPresetSchemas(p);
  p["judge"] = {{"type", "object"},
                {"properties",
                 {{"config", config}, {"params", params}, {"description", {{"type", "string"}}}}}};
  p["default_policy"] = {{"type", "string"}};
  p["default_criterion"] = {{"type", "string"}};
  p["scene_kinds"] = {{"type", "array"}, {"items", {{"type", "string"}}}};
  return {{"type", "object"},
          {"required", {"policies", "criteria", "judge", "default_policy", "default_criterion",
                        "default_preset", "scene_kinds"}},
          {"properties", p}};
}

}  // namespace

void addDefaultsRoutes(Router& router, const ApiContext& context) {
  if (!context.scenes || !context.episodes)
    throw std::invalid_argument("addDefaultsRoutes: no scene registry or episode manager");
  // The table is fixed for the server's life: built once, sent as text.
  const std::string body = dumpJson(defaultsOf(context));
  router.add("GET", "/api/defaults",
             [body](const Request&) { return Response{200, "application/json", body}; });
}

void documentDefaultsRoutes(nlohmann::json& paths) {
  paths["/api/defaults"]["get"] = {
      {"summary", "Every parameter a POST /api/episodes may set (params, judge), with its "
                  "default, range, unit and meaning; the criteria, policies, presets (with "
                  "their setups per scene kind) and scene kinds"},
      {"responses",
       {{"200",
         {{"description", "the parameters"},
          {"content", {{"application/json", {{"schema", defaultsSchema()}}}}}}}}}};
}

}  // namespace apm::server
