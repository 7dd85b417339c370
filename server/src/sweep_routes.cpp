#include "sweep_routes.hpp"

#include "apm/json/parse.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/request_json.hpp"
#include "api_shared.hpp"

namespace apm::server {
namespace {

// The results' formats and their content types.
struct ResultFormat {
  const char* name;
  const char* content_type;
};
constexpr ResultFormat kFormats[] = {{"json", "application/json"},
                                     {"csv", "text/csv; charset=utf-8"},
                                     {"episodes.csv", "text/csv; charset=utf-8"},
                                     {"md", "text/markdown; charset=utf-8"}};

SweepManager& need(const std::shared_ptr<SweepManager>& sweeps) {
  if (!sweeps) throw ApiError(501, "not_implemented", "this server runs no sweeps");
  return *sweeps;
}

Response results(const Request& r, SweepManager& sweeps) {
  const auto it = r.query.find("format");
  const std::string format = it == r.query.end() ? "json" : it->second;
  for (const ResultFormat& f : kFormats)
    if (format == f.name) return {200, f.content_type, sweeps.results(r.params.at("id"), format)};
  throw ApiError(422, "out_of_range", "format must be json, csv, episodes.csv or md (got '" + format + "')",
                 "format");
}

}  // namespace

void addSweepRoutes(Router& router, std::shared_ptr<SweepManager> sweeps) {
  router.add(
      "POST", "/api/sweeps",
      [sweeps](const Request& r) {
        // The backend checks the fields (it knows the policies and scene kinds).
        const nlohmann::json body = parseBody(r.body);
        if (!body.is_object()) throw ApiError(400, "bad_request", "the body must be a JSON object");
        return jsonReply(201, need(sweeps).create(body));
      });
  router.add("GET", "/api/sweeps", [sweeps](const Request&) { return jsonReply(200, need(sweeps).list()); });
  router.add("GET", "/api/sweeps/{id}",
             [sweeps](const Request& r) { return jsonReply(200, need(sweeps).get(r.params.at("id"))); });
  router.add("GET", "/api/sweeps/{id}/results",
             [sweeps](const Request& r) { return results(r, need(sweeps)); });
  router.add(
      "POST", "/api/sweeps/{id}/stop",
      [sweeps](const Request& r) { return jsonReply(200, need(sweeps).stop(r.params.at("id"))); });
}

namespace {

nlohmann::json sweepBodyDoc() {
  const nlohmann::json strings{{"type", "array"}, {"items", {{"type", "string"}}}, {"minItems", 1}};
  nlohmann::json p;
  p["policies"] = strings;
  p["policies"]["description"] = "default: naive, random, breyer, actpermoma";
  p["scene_kinds"] = strings;
  p["scene_kinds"]["description"] = "default: simple, complex, complex_hard";
  p["episodes"] = {{"type", "integer"}, {"minimum", 1}, {"description", "seeds per cell"}};
  p["seed_start"] = {{"type", "integer"}, {"minimum", 0}, {"default", 0}};
  p["criteria"] = strings;
  p["criteria"]["description"] = "which success criterion decides: reference, physical (default reference)";
  p["detectors"] = strings;
  p["detectors"]["description"] =
      "the policies' grasp detector, one cell per policy each: geometric, vgn (default geometric)";
  p["presets"] = strings;
  p["presets"]["description"] =
      "how the episodes are set up, one cell per policy each: reference (the authors' "
      "experiment), robot (what serves a real robot); default reference, so a sweep reproduces "
      "the paper";
  p["overrides"] = {{"type", "array"},
                    {"description", "each object one more cell per policy (a Table I row): "
                                    "quality_threshold, stable_window, ig_weight, momentum, and "
                                    "the setup's max_views, grasp_rule, baseline_arms, exec_check"},
                    {"items", {{"type", "object"}}}};
  p["threads"] = {{"type", "integer"}, {"minimum", 1}, {"description", "default: every core"}};
  return {{"type", "object"}, {"required", {"episodes"}}, {"additionalProperties", false}, {"properties", p}};
}

// json: the cells' rates with their intervals; csv, episodes.csv: a table; md: the paper's tables.
nlohmann::json resultsResponseDoc() {
  const nlohmann::json text{{"schema", {{"type", "string"}}}};
  return {{"description", "the results in the asked format"},
          {"content",
           {{"application/json", {{"schema", {{"$ref", "#/components/schemas/SweepResults"}}}}},
            {"text/csv", text},
            {"text/markdown", text}}}};
}

}  // namespace

void documentSweepRoutes(nlohmann::json& paths) {
  // The view schema/ws_messages.schema.json gives the WebSocket's sweep messages.
  const nlohmann::json sweep = jsonResponseDoc("the sweep: its spec with every default filled "
                                               "in, its progress (rate, ETA)",
                                               "#/components/schemas/SweepView");
  const nlohmann::json bearer = nlohmann::json::array({{{"bearer", nlohmann::json::array()}}});
  const nlohmann::json none = errorResponseDoc("this server runs no sweeps");
  paths["/api/sweeps"]["post"] = {
      {"summary", "Queue a sweep: policies x scene kinds x seeds x override sets x criteria x "
                  "detectors x presets; resumes over episodes already stored"},
      {"security", bearer},
      {"requestBody",
       {{"required", true}, {"content", {{"application/json", {{"schema", sweepBodyDoc()}}}}}}},
      {"responses",
       {{"201", sweep},
        {"400", errorResponseDoc("malformed body, unknown field or wrong type")},
        {"401", errorResponseDoc("a token is set and the request lacks it")},
        {"422", errorResponseDoc("a value out of range (named)")},
        {"429", errorResponseDoc("too many sweeps queued")},
        {"501", none}}}};
  paths["/api/sweeps"]["get"] = {{"summary", "Every sweep, newest first"},
                                 {"responses",
                                  {{"200", jsonResponseDoc("the sweeps", "#/components/schemas/SweepList")},
                                   {"501", none}}}};
  paths["/api/sweeps/{id}"]["get"] = {
      {"summary", "A sweep's status and progress (rate, ETA)"},
      {"parameters", idPathParameterDoc()},
      {"responses", {{"200", sweep}, {"404", errorResponseDoc("no such sweep")}, {"501", none}}}};
  nlohmann::json params = idPathParameterDoc();
  params.push_back({{"name", "format"},
                    {"in", "query"},
                    {"schema", {{"type", "string"}, {"enum", {"json", "csv", "episodes.csv", "md"}}, {"default", "json"}}}});
  paths["/api/sweeps/{id}/results"]["get"] = {
      {"summary", "The results so far: cells with SR / AR / GFR and 95% intervals (json), one row "
                  "per cell (csv), one per episode (episodes.csv), or the paper's tables (md)"},
      {"parameters", params},
      {"responses",
       {{"200", resultsResponseDoc()},
        {"404", errorResponseDoc("no such sweep")},
        {"422", errorResponseDoc("unknown format")},
        {"501", none}}}};
  paths["/api/sweeps/{id}/stop"]["post"] = {
      {"summary", "Stop a sweep: running episodes finish and are stored"},
      {"security", bearer},
      {"parameters", idPathParameterDoc()},
      {"responses",
       {{"200", sweep},
        {"401", errorResponseDoc("a token is set and the request lacks it")},
        {"404", errorResponseDoc("no such sweep")},
        {"409", errorResponseDoc("the sweep has ended")},
        {"501", none}}}};
}

}  // namespace apm::server
