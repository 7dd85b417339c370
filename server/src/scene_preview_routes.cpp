#include "scene_preview_routes.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "apm/server/api_error.hpp"
#include "api_shared.hpp"

namespace apm::server {
namespace {

constexpr const char* kPngSuffix = ".png";

// The scene file JSON of a registered scene; 404 naming "id" otherwise.
nlohmann::json sceneOf(const Request& r, const SceneRegistry& scenes) {
  const std::string& id = r.params.at("id");
  const auto record = scenes.find(id);
  if (!record) throw ApiError(404, "not_found", std::string("no scene '").append(id).append("'"), "id");
  return record->scene;
}

// "color.png" -> "color"; anything not in previewImages() is 422 naming "image".
std::string imageOf(const std::string& segment) {
  const std::string suffix(kPngSuffix);
  const bool png = segment.size() > suffix.size() &&
                   segment.compare(segment.size() - suffix.size(), suffix.size(), suffix) == 0;
  const std::string image = png ? segment.substr(0, segment.size() - suffix.size()) : std::string();
  const auto& images = previewImages();
  if (std::find(images.begin(), images.end(), image) == images.end())
    throw ApiError(422, "out_of_range",
                   std::string("unknown image '").append(segment).append("' (color.png, depth.png)"),
                   "image");
  return image;
}

int widthOf(const Request& r) {
  using L = RenderSizeLimits;
  return static_cast<int>(queryInteger(r, "w", L::kDefaultWidth, L::kMinWidth, L::kMaxWidth));
}

int heightOf(const Request& r) {
  using L = RenderSizeLimits;
  return static_cast<int>(queryInteger(r, "h", L::kDefaultHeight, L::kMinHeight, L::kMaxHeight));
}

// u and v are required: absent is 400 naming it; outside the picture 422.
int pixelCoordinate(const Request& r, const char* name, int size_px) {
  if (r.query.find(name) == r.query.end())
    throw ApiError(400, "bad_request", std::string(name).append(" is required"), name);
  return static_cast<int>(queryInteger(r, name, 0, 0, size_px - 1));
}

PreviewPixel pixelOf(const Request& r) {
  PreviewPixel p;
  p.width_px = widthOf(r);
  p.height_px = heightOf(r);
  p.u_px = pixelCoordinate(r, "u", p.width_px);
  p.v_px = pixelCoordinate(r, "v", p.height_px);
  return p;
}

// The routes' shared check: a server without a preview answers 501 before anything else.
ScenePreview& previewOf(const std::shared_ptr<ScenePreview>& preview) {
  if (!preview) throw ApiError(501, "not_implemented", "this server has no scene preview");
  return *preview;
}

nlohmann::json numbers(const std::string& description) {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"description", description}};
}

nlohmann::json footprintDoc(const std::string& description) {
  return {{"type", "array"},
          {"description", description},
          {"items", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}}}};
}

nlohmann::json poseDoc() {
  return {{"type", "object"},
          {"properties",
           {{"position_m", numbers("[x, y, z] in the world")},
            {"orientation_wxyz", numbers("unit quaternion [w, x, y, z], optical frame z forward, "
                                         "x right, y down")}}}};
}

nlohmann::json base2Doc() {
  return {{"type", "object"},
          {"properties",
           {{"x_m", {{"type", "number"}}}, {"y_m", {{"type", "number"}}}, {"yaw_rad", {{"type", "number"}}}}}};
}

nlohmann::json objectDoc() {
  nlohmann::json p;
  p["index"] = {{"type", "integer"}, {"description", "its index in scene.objects"}};
  p["id"] = {{"type", "string"}, {"description", "YCB model id, e.g. 025_mug"}};
  p["is_target"] = {{"type", "boolean"}, {"description", "the scene's target_index"}};
  p["footprint_m"] = footprintDoc("convex hull of the mesh's xy in the world, counter-clockwise");
  p["z_min_m"] = {{"type", "number"}};
  p["z_max_m"] = {{"type", "number"}};
  p["center_m"] = numbers("centre of the world bounds [x, y, z]");
  p["aabb"] = {{"type", "object"},
               {"properties", {{"min_m", numbers("[x, y, z]")}, {"max_m", numbers("[x, y, z]")}}}};
  p["mesh"] = {{"type", "object"},
               {"description", "world-frame triangles, vertex-clustered when finer than the server's "
                               "per-object cap (3000 by default); counter-clockwise seen from outside"},
               {"properties",
                {{"vertices_m", numbers("x, y, z of every vertex, flat")},
                 {"triangles", {{"type", "array"}, {"items", {{"type", "integer"}}},
                                {"description", "three vertex indices per triangle, flat"}}}}}};
  return {{"type", "object"}, {"properties", p}};
}

nlohmann::json geometryDoc() {
  nlohmann::json camera;
  camera["base"] = base2Doc();
  camera["torso_m"] = {{"type", "number"}};
  camera["pan_rad"] = {{"type", "number"}};
  camera["tilt_rad"] = {{"type", "number"}};
  camera["look_at_m"] = numbers("the point the head is pointed at: the rough target's centre");
  camera["T_W_C"] = poseDoc();
  camera["intrinsics"] = {{"type", "object"},
                          {"description", "the head camera's own pixels (fx_px, fy_px, cx_px, cy_px, "
                                          "width_px, height_px); a picture of w x h scales them"}};
  camera["near_m"] = {{"type", "number"}};
  camera["far_m"] = {{"type", "number"}, {"description", "the depth image's range"}};
  nlohmann::json p;
  p["table"] = {{"type", "object"},
                {"properties",
                 {{"footprint_m", footprintDoc("the top's four corners, counter-clockwise")},
                  {"top_z_m", {{"type", "number"}}}}}};
  p["objects"] = {{"type", "array"}, {"items", objectDoc()}};
  p["obstacles"] = {{"type", "array"},
                    {"items",
                     {{"type", "object"},
                      {"properties",
                       {{"footprint_m", footprintDoc("four corners, counter-clockwise")},
                        {"height_m", {{"type", "number"}}}}}}}};
  p["robot_start"] = base2Doc();
  p["target_rough_box"] = {{"type", "object"},
                           {"properties", {{"min_m", numbers("[x, y, z]")}, {"max_m", numbers("[x, y, z]")}}}};
  p["camera"] = {{"type", "object"},
                 {"description", "the head camera of an episode's first view: base 2 m from the rough "
                                 "target facing it, nominal torso, head pointed at the target"},
                 {"properties", camera}};
  return {{"type", "object"},
          {"required", {"table", "objects", "obstacles", "robot_start", "target_rough_box", "camera"}},
          {"properties", p}};
}

// OpenAPI 3.1 schemas are JSON Schema 2020-12: a field that may be null lists "null" as a type.
nlohmann::json pickDoc() {
  nlohmann::json p;
  p["object_index"] = {{"type", {"integer", "null"}}, {"description", "into scene.objects; null "
                                                                     "when the pixel shows no object"}};
  p["id"] = {{"type", {"string", "null"}}};
  p["point_m"] = {{"type", {"array", "null"}}, {"items", {{"type", "number"}}},
                  {"description", "the nearest surface along the pixel's ray; null: nothing (sky)"}};
  p["is_target"] = {{"type", "boolean"}};
  p["surface"] = {{"type", {"string", "null"}},
                  {"enum", {"object", "table", "obstacle", "floor", nullptr}}};
  return {{"type", "object"},
          {"required", {"object_index", "id", "point_m", "is_target", "surface"}},
          {"properties", p}};
}

nlohmann::json sizeParameterDoc(const char* name, const char* description, int lo, int hi, int fallback) {
  return {{"name", name},
          {"in", "query"},
          {"description", description},
          {"schema", {{"type", "integer"}, {"minimum", lo}, {"maximum", hi}, {"default", fallback}}}};
}

nlohmann::json sizeParametersDoc() {
  using L = RenderSizeLimits;
  nlohmann::json parameters = idPathParameterDoc();
  parameters.push_back(sizeParameterDoc("w", "picture width in pixels", L::kMinWidth, L::kMaxWidth, L::kDefaultWidth));
  parameters.push_back(sizeParameterDoc("h", "picture height in pixels", L::kMinHeight, L::kMaxHeight, L::kDefaultHeight));
  return parameters;
}

}  // namespace

void addScenePreviewRoutes(Router& router, std::shared_ptr<SceneRegistry> scenes,
                           std::shared_ptr<ScenePreview> preview) {
  if (!scenes) throw std::invalid_argument("addScenePreviewRoutes: no scene registry");
  router.add("GET", "/api/scenes/{id}/geometry", [scenes, preview](const Request& r) {
    ScenePreview& p = previewOf(preview);
    return Response{200, "application/json", p.geometryJson(sceneOf(r, *scenes))};
  });
  router.add("GET", "/api/scenes/{id}/camera/{image}", [scenes, preview](const Request& r) {
    ScenePreview& p = previewOf(preview);
    const nlohmann::json scene = sceneOf(r, *scenes);  // 404 first
    const std::string image = imageOf(r.params.at("image"));
    const std::vector<std::uint8_t> png = p.cameraPng(scene, image, widthOf(r), heightOf(r));
    return Response{200, "image/png", std::string(png.begin(), png.end())};
  });
  router.add("GET", "/api/scenes/{id}/pick", [scenes, preview](const Request& r) {
    ScenePreview& p = previewOf(preview);
    const nlohmann::json scene = sceneOf(r, *scenes);
    return jsonReply(200, p.pick(scene, pixelOf(r)));
  });
}

void documentScenePreviewRoutes(nlohmann::json& paths) {
  const nlohmann::json unavailable = errorResponseDoc("the robot model is not loaded yet, or too many "
                                                      "pictures wait; retry");
  const nlohmann::json none = errorResponseDoc("this server has no scene preview");
  paths["/api/scenes/{id}/geometry"]["get"] = {
      {"summary", "A scene's geometry for drawing it and choosing a target: table, objects with "
                  "world meshes and footprints, obstacles, the robot's start and the head camera of "
                  "an episode's first view"},
      {"parameters", idPathParameterDoc()},
      {"responses",
       {{"200", jsonSchemaResponseDoc("the geometry", geometryDoc())},
        {"404", errorResponseDoc("no scene with that id")},
        {"422", errorResponseDoc("the scene cannot be read")},
        {"501", none},
        {"503", unavailable}}}};
  nlohmann::json images = nlohmann::json::array();
  for (const std::string& i : previewImages()) images.push_back(i + kPngSuffix);
  nlohmann::json camera_parameters = sizeParametersDoc();
  const nlohmann::json image{{"name", "image"},
                             {"in", "path"},
                             {"required", true},
                             {"description", "color: the scene drawn from the head camera; depth: its "
                                             "depth image colour-mapped (near bright, no return black)"},
                             {"schema", {{"type", "string"}, {"enum", images}}}};
  camera_parameters.insert(camera_parameters.begin() + 1, image);  // after {id}
  paths["/api/scenes/{id}/camera/{image}"]["get"] = {
      {"summary", "The head camera's view of a scene before any episode (PNG); the picture covers "
                  "the camera's field of view at any w x h"},
      {"parameters", camera_parameters},
      {"responses",
       {{"200", pngResponseDoc("the picture")},
        {"400", errorResponseDoc("w or h not an integer")},
        {"404", errorResponseDoc("no scene with that id")},
        {"422", errorResponseDoc("unknown image or size out of range")},
        {"501", none},
        {"503", unavailable}}}};
  nlohmann::json pick_parameters = sizeParametersDoc();
  pick_parameters.push_back({{"name", "u"}, {"in", "query"}, {"required", true},
                             {"description", "pixel column in [0, w)"},
                             {"schema", {{"type", "integer"}, {"minimum", 0}}}});
  pick_parameters.push_back({{"name", "v"}, {"in", "query"}, {"required", true},
                             {"description", "pixel row in [0, h), 0 at the top"},
                             {"schema", {{"type", "integer"}, {"minimum", 0}}}});
  paths["/api/scenes/{id}/pick"]["get"] = {
      {"summary", "What pixel (u, v) of the w x h head camera picture shows: the nearest object, "
                  "table, obstacle or floor along its ray"},
      {"parameters", pick_parameters},
      {"responses",
       {{"200", jsonSchemaResponseDoc("the surface hit", pickDoc())},
        {"400", errorResponseDoc("u or v missing, or u, v, w, h not an integer")},
        {"404", errorResponseDoc("no scene with that id")},
        {"422", errorResponseDoc("u, v, w or h out of range, or the scene cannot be read")},
        {"501", none},
        {"503", unavailable}}}};
}

}  // namespace apm::server
