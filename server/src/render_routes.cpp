#include "render_routes.hpp"

#include <algorithm>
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

Response renderStep(const Request& r, EpisodeManager& episodes, StepRenderer& renderer) {
  const std::string& id = r.params.at("id");
  EpisodeLog log = episodes.log(id);  // 404 first: nothing else matters for an unknown id
  using L = RenderSizeLimits;
  RenderInput input;
  input.episode_id = id;
  input.view = viewOf(r.params.at("view"));
  input.width_px = static_cast<int>(queryInteger(r, "w", L::kDefaultWidth, L::kMinWidth, L::kMaxWidth));
  input.height_px = static_cast<int>(queryInteger(r, "h", L::kDefaultHeight, L::kMinHeight, L::kMaxHeight));
  if (log.snapshots.empty())
    throw ApiError(409, "conflict", "the episode has no step to draw yet", "step");
  const auto last = static_cast<long long>(log.snapshots.size()) - 1;
  input.step = static_cast<std::size_t>(queryInteger(r, "step", last, 0, last));
  input.result = std::move(log.result);
  input.request = std::move(log.request);
  input.snapshots = std::move(log.snapshots);
  const std::vector<std::uint8_t> png = renderer.renderPng(input);
  return Response{200, "image/png", std::string(png.begin(), png.end())};
}

}  // namespace

void addRenderRoutes(Router& router, std::shared_ptr<EpisodeManager> episodes,
                     std::shared_ptr<StepRenderer> renderer) {
  if (!episodes) throw std::invalid_argument("addRenderRoutes: no episode manager");
  router.add("GET", "/api/episodes/{id}/render/{view}", [episodes, renderer](const Request& r) {
    if (!renderer) throw ApiError(501, "not_implemented", "this server has no renderer");
    return renderStep(r, *episodes, *renderer);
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
       {{"200",
         {{"description", "the picture"},
          {"content", {{"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}},
        {"400", errorResponseDoc("w, h or step not an integer")},
        {"404", errorResponseDoc("no such episode")},
        {"409", errorResponseDoc("the episode has no step yet")},
        {"422", errorResponseDoc("unknown view, size out of range or step past the last")},
        {"503", errorResponseDoc("the renderer is busy (too many renders waiting)")}}}};
}

}  // namespace apm::server
