// The simulator's step renders on a real short episode (the episode loop over the simulated robot,
// stepped by the server's manager): every view is a PNG of the asked size; the overview shows the
// target's colour where the target projects; the depth view follows the camera; the same input
// gives the same bytes, whether the TSDF was rebuilt step by step or at once; renders asked from
// many threads all run on the one render thread; a full queue is 503; bad input is 422. The
// surface of a step lies on the scene and covers the target, grows with the steps, is the same
// whether the TSDF was rebuilt step by step or at once, is cached, and is served by its route.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

#include "../../apps/src/sim_step_renderer_views.hpp"
#include "../../server/src/render_routes.hpp"
#include "../episode/episode_test_util.hpp"
#include "../server/route_checks.hpp"
#include "full_queue.hpp"
#include "rgb_png.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/app/sim_step_renderer.hpp"
#include "apm/core/mesh_distance.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/episode_manager.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

using test::decodeRgbPng;
using Image = test::RgbImage;
using test::refusalWhileBusy;

// A short real episode, stepped by hand through the server's manager: its request, record and
// snapshots as the render route hands them over.
struct RealEpisode {
  explicit RealEpisode(sim::SceneKind kind = sim::SceneKind::Complex, std::uint64_t seed = 3) {
    server::EpisodeManagerConfig config;
    config.max_active = 4;
    config.max_kept = 10;
    manager = std::make_shared<server::EpisodeManager>(
        std::make_shared<SimEpisodeBackend>([] {
          return std::shared_ptr<const experiments::EpisodeRunner>(
              &experiments::test::runner(), [](const experiments::EpisodeRunner*) {});
        }),
        config);
    sim::SceneGenConfig scene = experiments::test::runner().config().scene;
    scene.kind = kind;
    scene.seed = seed;
    server::EpisodeRequest request;
    request.scene = sim::sceneToJson(sim::generateScene(scene));
    request.seed = seed;
    id = manager->create(request, {}, /*manual=*/true)["id"].get<std::string>();
    for (int i = 0; i < 4; ++i)
      if (manager->step(id)["status"] != "paused") break;
  }
  [[nodiscard]] server::RenderInput input(const std::string& view, int w = 160, int h = 120,
                                          std::optional<std::size_t> step = std::nullopt) const {
    server::EpisodeLog log = manager->log(id);
    server::RenderInput in;
    in.episode_id = id;
    in.request = log.request;
    in.result = log.result;
    in.snapshots = log.snapshots;
    in.step = step.value_or(log.snapshots.size() - 1);
    in.view = view;
    in.width_px = w;
    in.height_px = h;
    return in;
  }
  std::shared_ptr<server::EpisodeManager> manager;
  std::string id;
};

const RealEpisode& episode() {
  static const RealEpisode e;
  return e;
}

// A simple scene: no occluder hides the target from the first views.
const RealEpisode& simpleEpisode() {
  static const RealEpisode e(sim::SceneKind::Simple, 1);
  return e;
}

TEST(SimStepRenderer, EveryViewIsAPngOfTheAskedSize) {
  ASSERT_GE(episode().input("overview").snapshots.size(), 2u);
  SimStepRenderer r;
  for (const std::string& view : server::renderViews())
    for (const auto& [w, h] : {std::pair{160, 120}, std::pair{640, 480}, std::pair{17, 300}}) {
      const Image img = decodeRgbPng(r.renderPng(episode().input(view, w, h)));
      EXPECT_EQ(img.width, w) << view;
      EXPECT_EQ(img.height, h) << view;
      // Not one flat colour: something was drawn.
      std::set<std::array<int, 3>> colours;
      for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) colours.insert({img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]});
      EXPECT_GT(colours.size(), 4u) << view << " " << w << "x" << h;
    }
}

TEST(SimStepRenderer, TheOverviewShowsTheTargetsColourWhereTheTargetProjects) {
  const server::RenderInput in = episode().input("overview", 640, 480);
  const render::EpisodeModel model = render::parseEpisode(in);
  const core::CameraConfig cam = render::overviewCamera(640, 480);
  const Eigen::Isometry3d T_W_C = render::overviewPose(model);
  SimStepRenderer r;
  const Image img = decodeRgbPng(r.renderPng(in));
  // The target's red shows, and only inside the target's projected bounds.
  const core::Aabb box = sim::targetAabb(model.scene);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9);
  Eigen::Vector2d hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p_W((c & 1) ? box.max_m.x() : box.min_m.x(), (c & 2) ? box.max_m.y() : box.min_m.y(),
                              (c & 4) ? box.max_m.z() : box.min_m.z());
    const Eigen::Vector3d p_C = T_W_C.inverse() * p_W;
    const Eigen::Vector2d uv(cam.intrinsics.fx_px * p_C.x() / p_C.z() + cam.intrinsics.cx_px,
                             cam.intrinsics.fy_px * p_C.y() / p_C.z() + cam.intrinsics.cy_px);
    lo = lo.cwiseMin(uv);
    hi = hi.cwiseMax(uv);
  }
  ASSERT_TRUE((lo.array() > 0.0).all() && hi.x() < 640 && hi.y() < 480) << lo.transpose() << " " << hi.transpose();
  int inside = 0;
  int outside = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3i p = img.at(u, v);
      if (!(p.x() > 90 && p.x() > 3 * p.y() && p.x() > 3 * p.z())) continue;  // the target's red
      const bool in_box = u >= lo.x() - 1 && u <= hi.x() + 1 && v >= lo.y() - 1 && v <= hi.y() + 1;
      (in_box ? inside : outside) += 1;
    }
  EXPECT_GE(inside, 10) << "box " << lo.transpose() << " .. " << hi.transpose();
  EXPECT_EQ(outside, 0);
}

TEST(SimStepRenderer, TheDepthViewFollowsTheCamera) {
  const server::RenderInput first = episode().input("depth", 320, 240, 0);
  const server::RenderInput second = episode().input("depth", 320, 240, 1);
  ASSERT_NE(*first.snapshots[0], *first.snapshots[1]);
  ASSERT_NE(render::parseStep(*first.snapshots[0]).T_W_C.matrix(), render::parseStep(*first.snapshots[1]).T_W_C.matrix());
  SimStepRenderer r;
  const Image a = decodeRgbPng(r.renderPng(first));
  const Image b = decodeRgbPng(r.renderPng(second));
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) differ += a.rgb[i] != b.rgb[i];
  EXPECT_GT(differ, a.rgb.size() / 20);
  // The head camera sees the table: most pixels have a return (not black).
  std::size_t black = 0;
  for (int v = 0; v < a.height; ++v)
    for (int u = 0; u < a.width; ++u) black += a.at(u, v) == Eigen::Vector3i::Zero();
  EXPECT_LT(black, std::size_t(a.width * a.height) / 2);
}

TEST(SimStepRenderer, TheSameInputGivesTheSameBytesWhetherTheTsdfGrewStepByStepOrAtOnce) {
  const std::size_t last = episode().input("tsdf").step;
  SimStepRenderer stepped;
  std::vector<std::uint8_t> by_steps;
  for (std::size_t k = 0; k <= last; ++k) by_steps = stepped.renderPng(episode().input("tsdf", 200, 150, k));
  EXPECT_EQ(stepped.stats().tsdf_views_integrated, last + 1);  // one depth image per step
  SimStepRenderer fresh;
  EXPECT_EQ(fresh.renderPng(episode().input("tsdf", 200, 150, last)), by_steps);
  EXPECT_EQ(fresh.stats().tsdf_views_integrated, last + 1);
  // Going back rebuilds; the picture of a step does not change.
  const auto first = stepped.renderPng(episode().input("tsdf", 200, 150, 0));
  EXPECT_EQ(SimStepRenderer().renderPng(episode().input("tsdf", 200, 150, 0)), first);
  EXPECT_NE(first, by_steps);
  for (const std::string& view : server::renderViews())
    EXPECT_EQ(stepped.renderPng(episode().input(view)), fresh.renderPng(episode().input(view))) << view;
}

TEST(SimStepRenderer, RequestsFromManyThreadsAllRunOnTheRenderThread) {
  SimStepRenderer r(SimStepRendererConfig{64, 4});
  const std::vector<std::uint8_t> expected = r.renderPng(episode().input("paths"));
  std::vector<std::thread::id> callers;
  std::mutex callers_mutex;
  std::atomic<int> same{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      {
        std::lock_guard lock(callers_mutex);
        callers.push_back(std::this_thread::get_id());
      }
      const std::string view = server::renderViews()[std::size_t(t) % server::renderViews().size()];
      (void)r.renderPng(episode().input(view, 96, 64));
      same += r.renderPng(episode().input("paths")) == expected;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(same.load(), 6);
  const SimStepRendererStats s = r.stats();
  EXPECT_EQ(s.rendered, 13u);
  EXPECT_EQ(s.refused, 0u);
  ASSERT_EQ(s.ran_on.size(), 1u);
  EXPECT_EQ(*s.ran_on.begin(), s.render_thread);
  for (const auto& id : callers) EXPECT_NE(id, s.render_thread);
  EXPECT_NE(s.render_thread, std::this_thread::get_id());
}

// A slow render that holds a renderer's slot: the whole TSDF rebuilt at full size, for a fresh
// cache entry every attempt.
std::function<void(int)> slowRender(SimStepRenderer& r) {
  return [&r](int attempt) {
    server::RenderInput slow = episode().input("tsdf", 1920, 1080);
    slow.episode_id = "slow" + std::to_string(attempt);
    (void)r.renderPng(slow);
  };
}

TEST(SimStepRenderer, AFullQueueIs503) {
  SimStepRenderer r(SimStepRendererConfig{1, 1});
  const server::RenderInput other = episode().input("overview");
  const std::string refusal = refusalWhileBusy([&] { return r.pending(); }, slowRender(r),
                                               [&] { (void)r.renderPng(other); });
  EXPECT_EQ(refusal, "renderer busy: 1 renders under way; try again");
  EXPECT_GE(r.stats().refused, 1u);
  EXPECT_EQ(r.pending(), 0u);
  EXPECT_NO_THROW((void)r.renderPng(episode().input("overview")));  // free again
}

int statusOf(SimStepRenderer& r, const server::RenderInput& in, std::string* field = nullptr) {
  try {
    (void)r.renderPng(in);
  } catch (const server::ApiError& e) {
    if (field) *field = e.field();
    return e.status();
  }
  return 200;
}

TEST(SimStepRenderer, BadInputIs422NamingTheField) {
  SimStepRenderer r;
  std::string field;
  EXPECT_EQ(statusOf(r, episode().input("map"), &field), 422);
  EXPECT_EQ(field, "view");
  EXPECT_EQ(statusOf(r, episode().input("depth", 15, 100), &field), 422);
  EXPECT_EQ(field, "w");
  EXPECT_EQ(statusOf(r, episode().input("depth", 100, 1081), &field), 422);
  EXPECT_EQ(field, "h");
  EXPECT_EQ(statusOf(r, episode().input("depth", 100, 100, 99), &field), 422);
  EXPECT_EQ(field, "step");
  server::RenderInput broken = episode().input("overview");
  broken.episode_id = "broken";
  broken.request["scene"]["objects"] = 3;
  EXPECT_EQ(statusOf(r, broken, &field), 422);
  EXPECT_EQ(field, "scene");
  server::RenderInput no_config = episode().input("overview");
  no_config.episode_id = "no_config";
  no_config.result = nlohmann::json::object();
  EXPECT_EQ(statusOf(r, no_config, &field), 422);
  EXPECT_EQ(field, "result");
  server::RenderInput bad_step = episode().input("overview");
  bad_step.episode_id = "bad_step";
  bad_step.snapshots.back() = std::make_shared<const std::string>("{\"base\": 1}");
  EXPECT_EQ(statusOf(r, bad_step, &field), 422);
  EXPECT_EQ(field, "step");
  EXPECT_EQ(statusOf(r, episode().input("overview")), 200);  // the renderer goes on
}

// The server's render routes over the real episode's manager and `renderer`.
server::Router renderRoutesOver(const std::shared_ptr<SimStepRenderer>& renderer) {
  server::Router router;
  server::addRenderRoutes(router, episode().manager, renderer);
  return router;
}

TEST(SimStepRenderer, TheRouteServesItsPictures) {
  auto renderer = std::make_shared<SimStepRenderer>();
  const server::Router router = renderRoutesOver(renderer);
  const server::Response res = server::test::dispatchGet(router, "/api/episodes/" + episode().id + "/render/ig.png",
                                                         {{"w", "320"}, {"h", "200"}, {"step", "1"}});
  ASSERT_EQ(res.status, 200) << res.body;
  EXPECT_EQ(res.content_type, "image/png");
  const Image img = decodeRgbPng({res.body.begin(), res.body.end()});
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);
  EXPECT_EQ(std::vector<std::uint8_t>(res.body.begin(), res.body.end()),
            renderer->renderPng(episode().input("ig", 320, 200, 1)));
}

// The surface of one step, through the port.
server::StepSurface surfaceAt(SimStepRenderer& r, std::size_t step) {
  server::StepInput in = episode().input("tsdf", 160, 120, step);
  return r.surface(in);
}

void expectWellFormed(const server::StepSurface& s) {
  ASSERT_EQ(s.vertices_m.size() % 3, 0u);
  ASSERT_EQ(s.normals.size(), s.vertices_m.size());
  ASSERT_EQ(s.triangles.size() % 3, 0u);
  std::vector<bool> used(s.vertexCount(), false);
  for (const std::uint32_t i : s.triangles) {
    ASSERT_LT(i, s.vertexCount());
    used[i] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "every vertex is in a triangle";
  for (std::size_t v = 0; v < s.vertexCount(); ++v) {
    const Eigen::Vector3f n(s.normals[3 * v], s.normals[3 * v + 1], s.normals[3 * v + 2]);
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5f) << v;
  }
}

// How the surface after an episode's last step lies against the simulator's truth.
struct SurfaceFit {
  std::size_t vertices = 0;
  double farthest_from_scene_m = 0.0;
  std::size_t within_a_voxel_of_scene = 0;
  std::size_t within_2_voxels_of_target = 0;
  std::size_t facing_a_camera = 0;  // the normal points toward some camera of the episode
};

SurfaceFit fitOf(const RealEpisode& ep, SimStepRenderer& r) {
  const server::RenderInput in = ep.input("tsdf");
  const render::EpisodeModel model = render::parseEpisode(in);
  const server::StepSurface s = r.surface(in);
  expectWellFormed(s);
  EXPECT_DOUBLE_EQ(s.voxel_size_m, model.tsdf.voxelSize_m());
  EXPECT_GT(s.triangleCount(), 100u);
  const double voxel = s.voxel_size_m;
  const core::TsdfVolume grid(model.tsdf, core::TsdfVolume::originForTarget(model.rough_W.center(), model.rough_W.min_m.z(),
                                                                            model.tsdf.size_m));
  const core::Aabb region{grid.origin_W(), grid.origin_W() + Eigen::Vector3d::Constant(model.tsdf.size_m)};
  const core::MeshDistance scene(model.depth_mesh, region, 10 * voxel);
  const core::MeshDistance target(sim::objectWorldMeshes(model.scene)[std::size_t(model.scene.target_index)], region,
                                  10 * voxel);
  std::vector<Eigen::Vector3d> cameras;
  for (const auto& text : in.snapshots) cameras.push_back(render::parseStep(*text).T_W_C.translation());
  SurfaceFit fit;
  fit.vertices = s.vertexCount();
  for (std::size_t v = 0; v < s.vertexCount(); ++v) {
    const Eigen::Vector3d p(s.vertices_m[3 * v], s.vertices_m[3 * v + 1], s.vertices_m[3 * v + 2]);
    const Eigen::Vector3d n(s.normals[3 * v], s.normals[3 * v + 1], s.normals[3 * v + 2]);
    EXPECT_TRUE(region.contains(p)) << p.transpose();
    const double d = scene.distance(p);
    fit.farthest_from_scene_m = std::max(fit.farthest_from_scene_m, d);
    fit.within_a_voxel_of_scene += d < voxel;
    fit.within_2_voxels_of_target += target.distance(p) < 2 * voxel;
    fit.facing_a_camera += std::any_of(cameras.begin(), cameras.end(), [&](const Eigen::Vector3d& c) { return n.dot(c - p) > 0.0; });
  }
  std::printf("surface: %zu vertices, %zu triangles; farthest from the scene %.4f m (%.2f voxels), %zu within a "
              "voxel; %zu within 2 voxels of the target; %zu facing a camera\n",
              fit.vertices, s.triangleCount(), fit.farthest_from_scene_m, fit.farthest_from_scene_m / voxel,
              fit.within_a_voxel_of_scene, fit.within_2_voxels_of_target, fit.facing_a_camera);
  // A zero crossing lies within the truncation band of a real surface.
  EXPECT_LT(fit.farthest_from_scene_m, model.tsdf.truncation_m);
  EXPECT_GT(fit.within_a_voxel_of_scene, fit.vertices * 9 / 10);
  EXPECT_GT(fit.facing_a_camera, fit.vertices * 9 / 10);  // measured 94 % and 99 %; borders of the seen part curl
  return fit;
}

TEST(SimStepRenderer, TheSurfaceAfterTheLastStepLiesOnTheSceneAndCoversTheTarget) {
  SimStepRenderer r;
  (void)fitOf(episode(), r);  // complex: an occluder may hide the target, the surface still lies on the scene
  const SurfaceFit simple = fitOf(simpleEpisode(), r);
  EXPECT_GT(simple.within_2_voxels_of_target, simple.vertices / 4);
}

TEST(SimStepRenderer, TheSurfaceGrowsWithTheStepsAndIsTheSameWhicheverWayItWasReached) {
  const std::size_t last = episode().input("tsdf").step;
  SimStepRenderer stepped;
  std::vector<server::StepSurface> by_step;
  for (std::size_t k = 0; k <= last; ++k) by_step.push_back(surfaceAt(stepped, k));
  EXPECT_EQ(stepped.stats().tsdf_views_integrated, last + 1);  // one depth image per step
  for (const auto& s : by_step) expectWellFormed(s);
  EXPECT_GT(by_step.front().vertexCount(), 0u);
  EXPECT_LE(by_step.front().vertexCount(), by_step.back().vertexCount());
  EXPECT_NE(by_step.front().vertices_m, by_step.back().vertices_m);
  SimStepRenderer fresh;
  const server::StepSurface at_once = surfaceAt(fresh, last);
  EXPECT_EQ(at_once.vertices_m, by_step.back().vertices_m);
  EXPECT_EQ(at_once.normals, by_step.back().normals);
  EXPECT_EQ(at_once.triangles, by_step.back().triangles);
  // Asked again, or after the tsdf picture of the same step, nothing is integrated or extracted.
  (void)fresh.renderPng(episode().input("tsdf", 64, 48, last));
  EXPECT_EQ(surfaceAt(fresh, last).triangles, at_once.triangles);
  const SimStepRendererStats st = fresh.stats();
  EXPECT_EQ(st.surfaces, 2u);
  EXPECT_EQ(st.surfaces_extracted, 1u);
  EXPECT_EQ(st.rendered, 1u);
  EXPECT_EQ(st.tsdf_views_integrated, last + 1);
  ASSERT_EQ(st.ran_on.size(), 1u);
  EXPECT_EQ(*st.ran_on.begin(), st.render_thread);
}

TEST(SimStepRenderer, ASurfacePastTheLastStepIs422AndAFullQueueRefusesSurfacesToo) {
  SimStepRenderer r(SimStepRendererConfig{1, 1});
  server::StepInput past = episode().input("tsdf");
  past.step = past.snapshots.size();
  try {
    (void)r.surface(past);
    ADD_FAILURE() << "no error";
  } catch (const server::ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.field(), "step");
  }
  const server::StepInput other = episode().input("tsdf");
  const std::string refusal = refusalWhileBusy([&] { return r.pending(); }, slowRender(r),
                                               [&] { (void)r.surface(other); });
  EXPECT_EQ(refusal, "renderer busy: 1 renders under way; try again");
}

TEST(SimStepRenderer, TheSurfaceRouteAnswersTheRenderersMesh) {
  auto renderer = std::make_shared<SimStepRenderer>();
  const server::Router router = renderRoutesOver(renderer);
  const std::string path = "/api/episodes/" + episode().id + "/surface.json";
  const server::Response res = server::test::dispatchGet(router, path);
  ASSERT_EQ(res.status, 200) << res.body;
  const auto j = nlohmann::json::parse(res.body);
  const server::StepSurface s = renderer->surface(episode().input("tsdf"));
  EXPECT_EQ(j["episode"], episode().id);
  EXPECT_EQ(j["step"], episode().input("tsdf").step);
  EXPECT_EQ(j["triangles"].get<std::vector<std::uint32_t>>(), s.triangles);
  ASSERT_EQ(j["vertices_m"].size(), s.vertices_m.size());
  for (std::size_t i = 0; i < s.vertices_m.size(); ++i) {
    EXPECT_NEAR(j["vertices_m"][i].get<double>(), s.vertices_m[i], 0.6e-4) << i;
    EXPECT_NEAR(j["normals"][i].get<double>(), s.normals[i], 0.6e-4) << i;
  }
  server::test::expectError(server::test::dispatchGet(router, path, {{"step", "99"}}), 422, "step");
  std::printf("surface.json of the last step: %zu bytes for %zu vertices, %zu triangles\n", res.body.size(),
              s.vertexCount(), s.triangleCount());
}

}  // namespace
}  // namespace apm::app
