// The scene preview routes over a fake preview: each route hands the registered scene's JSON to
// the port with the asked image, size and pixel (default 640x480); an unknown scene is 404, a bad
// image, size or pixel 400/422 naming the field, a server without a preview 501; the answers pass
// through (JSON or image/png); the routes are in their OpenAPI fragment and the whole API's.
#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <set>

#include <nlohmann/json.hpp>

#include "../../server/src/scene_preview_routes.hpp"
#include "fake_backends.hpp"
#include "route_checks.hpp"

namespace apm::server {
namespace {

// Checks like every preview and answers with what it was asked.
struct FakeScenePreview final : ScenePreview {
  std::string geometryJson(const nlohmann::json& scene) override {
    remember(scene);
    return nlohmann::json{{"seed", scene["seed"]}}.dump();
  }
  std::vector<std::uint8_t> cameraPng(const nlohmann::json& scene, const std::string& image, int w,
                                      int h) override {
    if (busy) throw ApiError(503, "unavailable", "preview busy");
    checkPreviewImage(image);
    checkPreviewSize(w, h);
    remember(scene);
    const std::string text = "PNG " + image + " " + std::to_string(w) + "x" + std::to_string(h);
    return {text.begin(), text.end()};
  }
  nlohmann::json pick(const nlohmann::json& scene, const PreviewPixel& p) override {
    checkPreviewPixel(p);
    remember(scene);
    return {{"u", p.u_px}, {"v", p.v_px}, {"w", p.width_px}, {"h", p.height_px}};
  }
  void remember(const nlohmann::json& scene) {
    std::lock_guard lock(mutex);
    last_scene = scene;
  }
  bool busy = false;
  std::mutex mutex;
  nlohmann::json last_scene;
};

struct PreviewRoutes {
  PreviewRoutes() : context(test::testContext()) {
    preview = std::make_shared<FakeScenePreview>();
    addScenePreviewRoutes(router, context.scenes, preview);
    scene_id = context.scenes->create("complex", 7).id;
  }
  Response get(const std::string& path, std::map<std::string, std::string> query = {}) const {
    return test::dispatchGet(router, path, std::move(query));
  }
  ApiContext context;
  std::shared_ptr<FakeScenePreview> preview;
  Router router;
  std::string scene_id;
};

using test::expectError;

TEST(ScenePreviewRoutes, GeometryPassesTheScenesJsonThrough) {
  PreviewRoutes s;
  const Response r = s.get("/api/scenes/" + s.scene_id + "/geometry");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "application/json");
  EXPECT_EQ(nlohmann::json::parse(r.body)["seed"], 7);
  EXPECT_EQ(s.preview->last_scene, s.context.scenes->find(s.scene_id)->scene);
}

TEST(ScenePreviewRoutes, CameraDrawsTheAskedImageAt640x480ByDefault) {
  PreviewRoutes s;
  const std::string p = "/api/scenes/" + s.scene_id + "/camera/";
  const Response r = s.get(p + "color.png");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "image/png");
  EXPECT_EQ(r.body, "PNG color 640x480");
  EXPECT_EQ(s.get(p + "depth.png", {{"w", "16"}, {"h", "1080"}}).body, "PNG depth 16x1080");
  EXPECT_EQ(s.get(p + "color.png", {{"w", "1920"}}).body, "PNG color 1920x480");
}

TEST(ScenePreviewRoutes, AnUnknownImageOrABadSizeNamesTheField) {
  PreviewRoutes s;
  const std::string p = "/api/scenes/" + s.scene_id + "/camera/";
  expectError(s.get(p + "tsdf.png"), 422, "image");
  expectError(s.get(p + "color"), 422, "image");
  expectError(s.get(p + "color.jpg"), 422, "image");
  expectError(s.get(p + ".png"), 422, "image");
  expectError(s.get(p + "color.png", {{"w", "15"}}), 422, "w");
  expectError(s.get(p + "color.png", {{"h", "1081"}}), 422, "h");
  expectError(s.get(p + "depth.png", {{"w", "wide"}}), 400, "w");
}

TEST(ScenePreviewRoutes, PickPassesThePixelAndTheSize) {
  PreviewRoutes s;
  const std::string p = "/api/scenes/" + s.scene_id + "/pick";
  const Response r = s.get(p, {{"u", "639"}, {"v", "0"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body), (nlohmann::json{{"u", 639}, {"v", 0}, {"w", 640}, {"h", 480}}));
  EXPECT_EQ(nlohmann::json::parse(s.get(p, {{"u", "3"}, {"v", "99"}, {"w", "20"}, {"h", "100"}}).body),
            (nlohmann::json{{"u", 3}, {"v", 99}, {"w", 20}, {"h", 100}}));
}

TEST(ScenePreviewRoutes, APixelOutsideThePictureOrMissingNamesIt) {
  PreviewRoutes s;
  const std::string p = "/api/scenes/" + s.scene_id + "/pick";
  expectError(s.get(p, {{"u", "640"}, {"v", "0"}}), 422, "u");
  expectError(s.get(p, {{"u", "-1"}, {"v", "0"}}), 422, "u");
  expectError(s.get(p, {{"u", "0"}, {"v", "480"}}), 422, "v");
  expectError(s.get(p, {{"u", "20"}, {"v", "10"}, {"w", "20"}}), 422, "u");
  expectError(s.get(p, {{"u", "0"}, {"v", "20"}, {"h", "20"}}), 422, "v");
  expectError(s.get(p, {{"u", "0"}, {"v", "0"}, {"h", "10"}}), 422, "h");
  expectError(s.get(p, {{"u", "0"}, {"v", "0"}, {"w", "2000"}}), 422, "w");
  expectError(s.get(p, {{"v", "0"}}), 400, "u");
  expectError(s.get(p, {{"u", "0"}}), 400, "v");
  expectError(s.get(p, {{"u", "1.5"}, {"v", "0"}}), 400, "u");
}

TEST(ScenePreviewRoutes, AnUnknownSceneIs404BeforeAnythingElse) {
  PreviewRoutes s;
  expectError(s.get("/api/scenes/scene-99/geometry"), 404, "id");
  expectError(s.get("/api/scenes/scene-99/camera/map.png", {{"w", "1"}}), 404, "id");
  expectError(s.get("/api/scenes/scene-99/pick"), 404, "id");
}

TEST(ScenePreviewRoutes, ABusyPreviewIs503) {
  PreviewRoutes s;
  s.preview->busy = true;
  EXPECT_EQ(s.get("/api/scenes/" + s.scene_id + "/camera/color.png").status, 503);
}

TEST(ScenePreviewRoutes, WithoutAPreviewEveryRouteIs501AndWithoutScenesTheyAreRefused) {
  Router router;
  auto c = test::testContext();
  EXPECT_THROW(addScenePreviewRoutes(router, nullptr, std::make_shared<FakeScenePreview>()),
               std::invalid_argument);
  addScenePreviewRoutes(router, c.scenes, nullptr);
  const std::string id = c.scenes->create("simple", 1).id;
  for (const std::string path : {"/geometry", "/camera/color.png", "/pick"})
    expectError(test::dispatchGet(router, "/api/scenes/" + id + path), 501, "");
}

TEST(ScenePreviewRoutes, TheDocumentListsTheRoutes) {
  PreviewRoutes s;
  nlohmann::json paths = nlohmann::json::object();
  documentScenePreviewRoutes(paths);
  using Routes = std::set<std::pair<std::string, std::string>>;
  const auto documented = test::documentedRoutes(paths, {"501"});
  const auto served = s.router.routes();
  EXPECT_EQ(Routes(documented.begin(), documented.end()), Routes(served.begin(), served.end()));
  const auto& camera = paths["/api/scenes/{id}/camera/{image}"]["get"]["parameters"];
  ASSERT_EQ(camera.size(), 4u);
  EXPECT_EQ(camera[1]["schema"]["enum"], (nlohmann::json{"color.png", "depth.png"}));
  const auto& geometry = paths["/api/scenes/{id}/geometry"]["get"]["responses"]["200"];
  EXPECT_TRUE(geometry["content"]["application/json"]["schema"]["properties"].contains("camera"));
}

TEST(ScenePreviewRoutes, TheApiServesAndDocumentsThemWithOrWithoutAPreview) {
  ApiContext c = test::testContext();
  const auto without = makeApiRouter(c)->routes();
  c.preview = std::make_shared<FakeScenePreview>();
  const auto with = makeApiRouter(c)->routes();
  EXPECT_EQ(with, without);
  const nlohmann::json doc = openApiDocument(c.info);
  for (const std::string path : {"/api/scenes/{id}/geometry", "/api/scenes/{id}/camera/{image}",
                                  "/api/scenes/{id}/pick"}) {
    EXPECT_NE(std::find(with.begin(), with.end(), std::pair<std::string, std::string>("GET", path)), with.end()) << path;
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  }
}

}  // namespace
}  // namespace apm::server
