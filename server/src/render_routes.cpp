#include "render_routes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "apm/server/api_error.hpp"
#include "api_shared.hpp"

namespace apm::server {
namespace {

constexpr const char* kPngSuffix = ".png";

// "overview.png" -> "overview"; anything not in renderViews() is 422.
std::string viewOf(const std::string& segment) {
  const std::string suffix(kPngSuffix);
  const bool png = segment.size() > suffix.size() &&
                   segment.compare(segment.size() - suffix.size(), suffix.size(), suffix) == 0;
  const std::string view = png ? segment.substr(0, segment.size() - suffix.size()) : std::string();
  const auto& views = renderViews();
  if (std::find(views.begin(), views.end(), view) == views.end())
    throw ApiError(422, "out_of_range",
                   std::string("unknown view '").append(segment).append(
                       "' (overview.png, tsdf.png, ig.png, paths.png, depth.png)"),
                   "view");
  return view;
}

// The episode's log as a step input, the step from ?step= (default the last). 409 without steps.
void fillStep(const Request& r, EpisodeLog log, StepInput& input) {
  input.episode_id = r.params.at("id");
  if (log.snapshots.empty())
    throw ApiError(409, "conflict", "the episode has no step to draw yet", "step");
  const auto last = static_cast<long long>(log.snapshots.size()) - 1;
  input.step = static_cast<std::size_t>(queryInteger(r, "step", last, 0, last));
  input.result = std::move(log.result);
  input.request = std::move(log.request);
  input.snapshots = std::move(log.snapshots);
}

Response renderStep(const Request& r, EpisodeManager& episodes, StepRenderer& renderer) {
  EpisodeLog log = episodes.log(r.params.at("id"));  // 404 first: nothing else matters for an unknown id
  using L = RenderSizeLimits;
  RenderInput input;
  input.view = viewOf(r.params.at("view"));
  input.width_px = static_cast<int>(queryInteger(r, "w", L::kDefaultWidth, L::kMinWidth, L::kMaxWidth));
  input.height_px = static_cast<int>(queryInteger(r, "h", L::kDefaultHeight, L::kMinHeight, L::kMaxHeight));
  fillStep(r, std::move(log), input);
  const std::vector<std::uint8_t> png = renderer.renderPng(input);
  return Response{200, "image/png", std::string(png.begin(), png.end())};
}

// Rounded to 1 / per_unit (coordinates to 0.1 mm, normals to 1e-4), far below a voxel: about
// half the text of a float widened to double. Divided last, so 2.0123 prints as 2.0123.
nlohmann::json roundedArray(const std::vector<float>& values, double per_unit) {
  nlohmann::json out = nlohmann::json::array();
  out.get_ref<nlohmann::json::array_t&>().reserve(values.size());
  for (const float v : values) out.push_back(std::round(static_cast<double>(v) * per_unit) / per_unit);
  return out;
}

Response surfaceOfStep(const Request& r, EpisodeManager& episodes, StepRenderer& renderer) {
  StepInput input;
  fillStep(r, episodes.log(r.params.at("id")), input);
  const StepSurface surface = renderer.surface(input);
  return jsonReply(200, {{"episode", input.episode_id},
                         {"step", input.step},
                         {"voxel_size_m", surface.voxel_size_m},
                         {"vertices_m", roundedArray(surface.vertices_m, 1e4)},
                         {"normals", roundedArray(surface.normals, 1e4)},
                         {"triangles", surface.triangles}});
}

nlohmann::json numberArrayDoc(const char* type, const char* description) {
  return {{"type", "array"}, {"items", {{"type", type}}}, {"description", description}};
}

void documentSurfaceRoute(nlohmann::json& paths) {
  nlohmann::json parameters = idPathParameterDoc();
  parameters.push_back({{"name", "step"},
                        {"in", "query"},
                        {"description", "step index (0-based); default the last step"},
                        {"schema", {{"type", "integer"}, {"minimum", 0}}}});
  const nlohmann::json surface = {
      {"type", "object"},
      {"required", {"episode", "step", "voxel_size_m", "vertices_m", "normals", "triangles"}},
      {"additionalProperties", false},
      {"properties",
       {{"episode", {{"type", "string"}}},
        {"step", {{"type", "integer"}, {"minimum", 0}}},
        {"voxel_size_m", {{"type", "number"}}},
        {"vertices_m", numberArrayDoc("number", "x, y, z per vertex, world frame, to 0.1 mm")},
        {"normals", numberArrayDoc("number", "unit nx, ny, nz per vertex, toward free space")},
        {"triangles", numberArrayDoc("integer", "3 vertex indices per triangle, counter-clockwise "
                                                "seen from outside")}}}};
  paths["/api/episodes/{id}/surface.json"]["get"] = {
      {"summary", "The target TSDF's zero-level surface after one step (a triangle mesh)"},
      {"description", "The TSDF rebuilt from the episode's logged camera poses, as the tsdf render "
                      "draws it; its surface by surface nets over observed voxels (empty while "
                      "nothing of the target is observed)."},
      {"parameters", parameters},
      {"responses",
       {{"200", jsonSchemaResponseDoc("the surface", surface)},
        {"400", errorResponseDoc("step not an integer")},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("the episode has no step yet")},
        {"422", errorResponseDoc("step past the last")},
        {"501", errorResponseDoc("this server has no renderer")},
        {"503", errorResponseDoc("the renderer is busy (too many renders waiting)")}}}};
}

}  // namespace

void addRenderRoutes(Router& router, std::shared_ptr<EpisodeManager> episodes,
                     std::shared_ptr<StepRenderer> renderer) {
  if (!episodes) throw std::invalid_argument("addRenderRoutes: no episode manager");
  router.add("GET", "/api/episodes/{id}/render/{view}", [episodes, renderer](const Request& r) {
    if (!renderer) throw ApiError(501, "not_implemented", "this server has no renderer");
    return renderStep(r, *episodes, *renderer);
  });
  router.add("GET", "/api/episodes/{id}/surface.json", [episodes, renderer](const Request& r) {
    if (!renderer) throw ApiError(501, "not_implemented", "this server has no renderer");
    return surfaceOfStep(r, *episodes, *renderer);
  });
}

void documentRenderRoutes(nlohmann::json& paths) {
  using L = RenderSizeLimits;
  nlohmann::json views = nlohmann::json::array();
  for (const std::string& v : renderViews()) views.push_back(v + kPngSuffix);
  nlohmann::json parameters = idPathParameterDoc();
  parameters.push_back(
      {{"name", "view"},
       {"in", "path"},
       {"required", true},
       {"description", "overview: table, objects, obstacles, the robot and its path so far; "
                       "tsdf: the target TSDF after that step, voxels coloured by value; "
                       "ig: candidate views coloured by information gain; paths: candidate paths "
                       "coloured by utility, the chosen one highlighted, stable grasps; depth: "
                       "the head camera's depth image"},
       {"schema", {{"type", "string"}, {"enum", views}}}});
  parameters.push_back({{"name", "w"},
                        {"in", "query"},
                        {"description", "image width in pixels"},
                        {"schema",
                         {{"type", "integer"},
                          {"minimum", L::kMinWidth},
                          {"maximum", L::kMaxWidth},
                          {"default", L::kDefaultWidth}}}});
  parameters.push_back({{"name", "h"},
                        {"in", "query"},
                        {"description", "image height in pixels"},
                        {"schema",
                         {{"type", "integer"},
                          {"minimum", L::kMinHeight},
                          {"maximum", L::kMaxHeight},
                          {"default", L::kDefaultHeight}}}});
  parameters.push_back({{"name", "step"},
                        {"in", "query"},
                        {"description", "step index (0-based); default the last step"},
                        {"schema", {{"type", "integer"}, {"minimum", 0}}}});
  paths["/api/episodes/{id}/render/{view}"]["get"] = {
      {"summary", "An offscreen render of one step of an episode (PNG)"},
      {"parameters", parameters},
      {"responses",
       {{"200", pngResponseDoc("the picture")},
        {"400", errorResponseDoc("w, h or step not an integer")},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("the episode has no step yet")},
        {"422", errorResponseDoc("unknown view, size out of range or step past the last")},
        {"501", errorResponseDoc("this server has no renderer")},
        {"503", errorResponseDoc("the renderer is busy (too many renders waiting)")}}}};
  documentSurfaceRoute(paths);
}

}  // namespace apm::server
