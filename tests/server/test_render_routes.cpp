// The render route over a scripted backend and a fake renderer: the renderer gets the episode's
// request, record and snapshots with the asked view, size and step (defaults 640x480, the last
// step); bad views, sizes and steps, unknown episodes and episodes without a step are JSON errors
// naming the field; the PNG comes back as image/png; the surface route answers the renderer's
// mesh as flat arrays with the same errors; both routes are in their OpenAPI fragment.
#include <gtest/gtest.h>

#include <mutex>

#include <nlohmann/json.hpp>

#include "../../server/src/render_routes.hpp"
#include "fake_backends.hpp"
#include "route_checks.hpp"

namespace apm::server {
namespace {

// Checks its input like every renderer and answers with bytes naming what it was asked.
struct FakeStepRenderer final : StepRenderer {
  std::vector<std::uint8_t> renderPng(const RenderInput& input) override {
    if (busy) throw ApiError(503, "busy", "renderer busy");
    checkRenderInput(input);
    {
      std::lock_guard lock(mutex);
      last = input;
    }
    const std::string text = "PNG " + input.view + " " + std::to_string(input.width_px) + "x" +
                             std::to_string(input.height_px) + " step " + std::to_string(input.step);
    return {text.begin(), text.end()};
  }
  // One triangle whose x says which step it was asked for.
  StepSurface surface(const StepInput& input) override {
    if (busy) throw ApiError(503, "busy", "renderer busy");
    checkStepInput(input);
    {
      std::lock_guard lock(mutex);
      last_surface = input;
    }
    StepSurface s;
    s.voxel_size_m = 0.0075;
    const float x = static_cast<float>(input.step);
    s.vertices_m = {x, 0.0f, 0.5f, x + 0.0123456f, 0.0f, 0.5f, x, 0.01f, 0.5f};
    s.normals = {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.6f, 0.8f};
    s.triangles = {0, 1, 2};
    return s;
  }
  bool busy = false;
  std::mutex mutex;
  RenderInput last;
  StepInput last_surface;
};

struct RenderRoutes {
  explicit RenderRoutes(int steps = 3) : context(test::testContext(10000, steps, 0)) {
    renderer = std::make_shared<FakeStepRenderer>();
    addRenderRoutes(router, context.episodes, renderer);
  }
  // A manual episode on a fake scene, stepped `steps` times.
  std::string episode(int steps) {
    EpisodeRequest r;
    r.scene = {{"kind", "simple"}, {"seed", 5}};
    r.seed = 9;
    const std::string id = context.episodes->create(r, {}, /*manual=*/true)["id"].get<std::string>();
    for (int i = 0; i < steps; ++i) context.episodes->step(id);
    return id;
  }
  Response get(const std::string& path, std::map<std::string, std::string> query = {}) const {
    return test::dispatchGet(router, path, std::move(query));
  }
  ApiContext context;
  std::shared_ptr<FakeStepRenderer> renderer;
  Router router;
};

using test::expectError;

TEST(RenderRoutes, DrawsTheLastStepAt640x480ByDefault) {
  RenderRoutes s;
  const std::string id = s.episode(2);
  const Response r = s.get("/api/episodes/" + id + "/render/overview.png");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "image/png");
  EXPECT_EQ(r.body, "PNG overview 640x480 step 1");
  const RenderInput& in = s.renderer->last;
  EXPECT_EQ(in.episode_id, id);
  EXPECT_EQ(in.request["seed"], 9);
  EXPECT_EQ(in.request["scene"]["kind"], "simple");
  EXPECT_EQ(in.result["steps"], 2);  // the fake backend's record
  ASSERT_EQ(in.snapshots.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(*in.snapshots[1])["step"], 1);
}

TEST(RenderRoutes, PassesTheAskedViewSizeAndStep) {
  RenderRoutes s;
  const std::string id = s.episode(3);
  for (const std::string& view : renderViews()) {
    const Response r = s.get("/api/episodes/" + id + "/render/" + view + ".png",
                             {{"w", "16"}, {"h", "1080"}, {"step", "0"}});
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.body, "PNG " + view + " 16x1080 step 0");
  }
  EXPECT_EQ(s.get("/api/episodes/" + id + "/render/depth.png", {{"w", "1920"}, {"step", "2"}}).body,
            "PNG depth 1920x480 step 2");
}

TEST(RenderRoutes, AnUnknownViewIs422) {
  RenderRoutes s;
  const std::string id = s.episode(1);
  expectError(s.get("/api/episodes/" + id + "/render/map.png"), 422, "view");
  expectError(s.get("/api/episodes/" + id + "/render/overview"), 422, "view");
  expectError(s.get("/api/episodes/" + id + "/render/overview.jpg"), 422, "view");
  expectError(s.get("/api/episodes/" + id + "/render/.png"), 422, "view");
}

TEST(RenderRoutes, ABadSizeIs400Or422NamingIt) {
  RenderRoutes s;
  const std::string p = "/api/episodes/" + s.episode(1) + "/render/tsdf.png";
  expectError(s.get(p, {{"w", "wide"}}), 400, "w");
  expectError(s.get(p, {{"w", "64.5"}}), 400, "w");
  expectError(s.get(p, {{"w", ""}}), 400, "w");
  expectError(s.get(p, {{"h", "1e3"}}), 400, "h");
  expectError(s.get(p, {{"w", "15"}}), 422, "w");
  expectError(s.get(p, {{"w", "1921"}}), 422, "w");
  expectError(s.get(p, {{"h", "1081"}}), 422, "h");
  expectError(s.get(p, {{"h", "-20"}}), 422, "h");
  expectError(s.get(p, {{"w", "99999999999999999999"}}), 400, "w");
}

TEST(RenderRoutes, AStepOutOfRangeIs422AndNotAnIntegerIs400) {
  RenderRoutes s;
  const std::string p = "/api/episodes/" + s.episode(3) + "/render/ig.png";
  expectError(s.get(p, {{"step", "3"}}), 422, "step");
  expectError(s.get(p, {{"step", "-1"}}), 422, "step");
  expectError(s.get(p, {{"step", "two"}}), 400, "step");
  EXPECT_EQ(s.get(p, {{"step", "2"}}).status, 200);
}

TEST(RenderRoutes, AnUnknownEpisodeIs404AndOneWithoutStepsIs409) {
  RenderRoutes s;
  expectError(s.get("/api/episodes/nope/render/overview.png"), 404, "id");
  expectError(s.get("/api/episodes/nope/render/map.png", {{"w", "1"}}), 404, "id");
  const std::string fresh = s.episode(0);
  expectError(s.get("/api/episodes/" + fresh + "/render/overview.png"), 409, "step");
}

TEST(RenderRoutes, ABusyRendererIs503) {
  RenderRoutes s;
  const std::string id = s.episode(1);
  s.renderer->busy = true;
  const Response r = s.get("/api/episodes/" + id + "/render/paths.png");
  EXPECT_EQ(r.status, 503) << r.body;
}

TEST(RenderRoutes, TheDocumentListsTheRoute) {
  RenderRoutes s;
  nlohmann::json paths = nlohmann::json::object();
  documentRenderRoutes(paths);
  EXPECT_EQ(test::documentedRoutes(paths), s.router.routes());
  const auto& params = paths["/api/episodes/{id}/render/{view}"]["get"]["parameters"];
  ASSERT_EQ(params.size(), 5u);
  EXPECT_EQ(params[1]["schema"]["enum"].size(), renderViews().size());
  EXPECT_EQ(params[2]["schema"]["default"], 640);
  const auto& surface = paths["/api/episodes/{id}/surface.json"]["get"];
  EXPECT_EQ(surface["parameters"].size(), 2u);
  EXPECT_EQ(surface["responses"]["200"]["content"]["application/json"]["schema"]["required"].size(), 6u);
  for (const char* status : {"404", "409", "422", "501", "503"}) EXPECT_TRUE(surface["responses"].contains(status)) << status;
}

TEST(RenderRoutes, TheSurfaceOfTheLastStepByDefaultAsFlatArrays) {
  RenderRoutes s;
  const std::string id = s.episode(3);
  const Response r = s.get("/api/episodes/" + id + "/surface.json");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"episode", "normals", "step", "triangles", "vertices_m", "voxel_size_m"}));
  EXPECT_EQ(j["episode"], id);
  EXPECT_EQ(j["step"], 2);
  EXPECT_DOUBLE_EQ(j["voxel_size_m"].get<double>(), 0.0075);
  EXPECT_EQ(j["triangles"], nlohmann::json::parse("[0, 1, 2]"));
  ASSERT_EQ(j["vertices_m"].size(), 9u);
  EXPECT_DOUBLE_EQ(j["vertices_m"][0].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["vertices_m"][3].get<double>(), 2.0123);  // to 0.1 mm
  EXPECT_DOUBLE_EQ(j["normals"][7].get<double>(), 0.6);
  const StepInput& in = s.renderer->last_surface;
  EXPECT_EQ(in.episode_id, id);
  EXPECT_EQ(in.snapshots.size(), 3u);
  EXPECT_EQ(in.request["seed"], 9);
  EXPECT_EQ(in.result["steps"], 3);
  const Response first = s.get("/api/episodes/" + id + "/surface.json", {{"step", "0"}});
  ASSERT_EQ(first.status, 200) << first.body;
  EXPECT_EQ(nlohmann::json::parse(first.body)["step"], 0);
  EXPECT_EQ(s.renderer->last_surface.step, 0u);
}

TEST(RenderRoutes, SurfaceErrorsAreTheRendersErrors) {
  RenderRoutes s;
  const std::string p = "/api/episodes/" + s.episode(2) + "/surface.json";
  expectError(s.get(p, {{"step", "2"}}), 422, "step");
  expectError(s.get(p, {{"step", "-1"}}), 422, "step");
  expectError(s.get(p, {{"step", "last"}}), 400, "step");
  expectError(s.get("/api/episodes/nope/surface.json"), 404, "id");
  expectError(s.get("/api/episodes/" + s.episode(0) + "/surface.json"), 409, "step");
  s.renderer->busy = true;
  EXPECT_EQ(s.get(p).status, 503);
}

TEST(RenderRoutes, WithoutARendererTheRouteIs501AndWithoutEpisodesItIsRefused) {
  Router router;
  auto c = test::testContext();
  EXPECT_THROW(addRenderRoutes(router, nullptr, std::make_shared<FakeStepRenderer>()),
               std::invalid_argument);
  addRenderRoutes(router, c.episodes, nullptr);
  EXPECT_EQ(test::dispatchGet(router, "/api/episodes/episode-1/render/overview.png").status, 501);
  EXPECT_EQ(test::dispatchGet(router, "/api/episodes/episode-1/surface.json").status, 501);
}

}  // namespace
}  // namespace apm::server
