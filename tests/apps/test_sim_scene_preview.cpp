// The simulator's scene preview on generated scenes: the geometry's footprints hold each object's
// true position and its meshes are world-frame, bounded and well formed; the camera is exactly an
// episode's first view, of the runner it is configured with; a pick where the target's centre
// projects (through the returned camera) returns the target, and the colour picture shows the
// target's red there; a pixel looking up is nothing; pictures are PNGs of the asked size and the
// same scene gives the same bytes, from any thread; bad input is 422, a missing robot model and a
// full picture queue 503.
// Prints the timings it measured.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <set>
#include <iostream>
#include <thread>

#include "../episode/episode_test_util.hpp"
#include "full_queue.hpp"
#include "rgb_png.hpp"
#include "apm/app/sim_scene_preview.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

using test::decodeRgbPng;
using Image = test::RgbImage;
using test::refusalWhileBusy;

sim::Scene sceneOf(sim::SceneKind kind, std::uint64_t seed) {
  sim::SceneGenConfig c = experiments::EpisodeRunnerConfig{}.scene;  // the server's scenes
  c.kind = kind;
  c.seed = seed;
  return sim::generateScene(c);
}

RobotModelSource testModel() {
  return [] { return experiments::test::model(); };
}

SimScenePreview& preview() {
  static SimScenePreview p(testModel());
  return p;
}

Eigen::Vector3d vec3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Eigen::Isometry3d poseOf(const nlohmann::json& j) {
  const nlohmann::json& q = j.at("orientation_wxyz");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>())
                   .normalized().toRotationMatrix();
  T.translation() = vec3(j.at("position_m"));
  return T;
}

// The first step of an episode on `scene` (naive policy, no reachability map: the first view
// does not depend on it).
core::StepSnapshot firstStepOf(const sim::Scene& scene, std::uint64_t seed,
                               const experiments::EpisodeRunnerConfig& runner_config = {}) {
  experiments::EpisodeSpec spec;
  spec.policy = "naive";
  spec.seed = seed;
  const experiments::EpisodeRunner runner(experiments::test::model(), nullptr, runner_config);
  const auto session = runner.open(scene, spec);
  core::StepSnapshot first;
  EXPECT_TRUE(session->step(&first)) << "no first step";
  return first;
}

void expectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
  EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9);
}

// Where a world point lands in a w x h picture of the returned camera (scene_preview.hpp's rule).
Eigen::Vector2d project(const nlohmann::json& camera, const Eigen::Vector3d& p_W, int w, int h) {
  const Eigen::Vector3d p_C = poseOf(camera["T_W_C"]).inverse() * p_W;
  const nlohmann::json& k = camera["intrinsics"];
  const double sx = double(w) / k["width_px"].get<double>();
  const double sy = double(h) / k["height_px"].get<double>();
  const double u = (k["cx_px"].get<double>() + 0.5) * sx - 0.5 + k["fx_px"].get<double>() * sx * p_C.x() / p_C.z();
  const double v = (k["cy_px"].get<double>() + 0.5) * sy - 0.5 + k["fy_px"].get<double>() * sy * p_C.y() / p_C.z();
  return {u, v};
}

// Inside or on a counter-clockwise convex polygon.
bool inside(const nlohmann::json& polygon, const Eigen::Vector2d& p) {
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a(polygon[i][0].get<double>(), polygon[i][1].get<double>());
    const Eigen::Vector2d b(polygon[(i + 1) % n][0].get<double>(), polygon[(i + 1) % n][1].get<double>());
    if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < -1e-9) return false;
  }
  return n >= 3;
}

double signedArea(const nlohmann::json& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % polygon.size()];
    a += p[0].get<double>() * q[1].get<double>() - q[0].get<double>() * p[1].get<double>();
  }
  return 0.5 * a;
}

template <class F>
double millisecondsPerCall(int calls, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / calls;
}

TEST(SimScenePreview, FootprintsHoldEachObjectsTruePositionAndMeshesAreWellFormed) {
  for (const auto kind : {sim::SceneKind::Simple, sim::SceneKind::Complex, sim::SceneKind::ComplexOccluded}) {
    const sim::Scene scene = sceneOf(kind, 4);
    const std::string text = preview().geometryJson(sim::sceneToJson(scene));
    EXPECT_LT(text.size(), 1'000'000u);
    const nlohmann::json g = nlohmann::json::parse(text);
    ASSERT_EQ(g["objects"].size(), scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const nlohmann::json& o = g["objects"][i];
      const Eigen::Vector3d p = scene.objects[i].pose.position_m;
      EXPECT_EQ(o["index"], i);
      EXPECT_EQ(o["id"], scene.objects[i].model_id);
      EXPECT_EQ(o["is_target"], static_cast<int>(i) == scene.target_index);
      EXPECT_TRUE(inside(o["footprint_m"], p.head<2>())) << o["id"] << " " << o["footprint_m"];
      EXPECT_GT(signedArea(o["footprint_m"]), 0.0) << "counter-clockwise";
      EXPECT_LE(o["z_min_m"].get<double>(), p.z() + 1e-4);
      EXPECT_GT(o["z_max_m"].get<double>(), p.z());
      const core::Aabb truth = sim::objectWorldAabb(scene, i);
      EXPECT_LT((vec3(o["center_m"]) - truth.center()).norm(), 1e-3) << o["id"];
      const auto& v = o["mesh"]["vertices_m"];
      const auto& t = o["mesh"]["triangles"];
      EXPECT_EQ(v.size() % 3, 0u);
      EXPECT_EQ(t.size() % 3, 0u);
      EXPECT_GT(t.size(), 0u);
      EXPECT_LE(t.size() / 3, 3000u);
      for (const auto& index : t) EXPECT_LT(index.get<std::size_t>(), v.size() / 3);
      for (std::size_t k = 0; k < v.size(); k += 3)  // world frame: within the object's true bounds
        EXPECT_TRUE(truth.inflated(Eigen::Vector3d::Constant(1e-3)).contains(vec3({v[k], v[k + 1], v[k + 2]})));
    }
    const Eigen::Vector2d table = scene.table.center_xy_m;
    EXPECT_TRUE(inside(g["table"]["footprint_m"], table));
    EXPECT_DOUBLE_EQ(g["table"]["top_z_m"].get<double>(), scene.table.height_m);
    ASSERT_EQ(g["obstacles"].size(), scene.obstacles.size());
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
      EXPECT_TRUE(inside(g["obstacles"][k]["footprint_m"], scene.obstacles[k].center_xy_m));
      EXPECT_EQ(g["obstacles"][k]["height_m"], scene.obstacles[k].size_m.z());
    }
    EXPECT_EQ(g["robot_start"]["x_m"], scene.robot_start.x_m);
    EXPECT_EQ(vec3(g["target_rough_box"]["min_m"]), scene.target_rough_box.min_m);
    EXPECT_EQ(g["camera"]["intrinsics"]["width_px"], 320);
    EXPECT_EQ(g["camera"]["intrinsics"]["fx_px"], 230.5);
  }
}

TEST(SimScenePreview, FineMeshesAreClusteredUnderTheCap) {
  SimScenePreviewConfig config;
  config.max_object_triangles = 40;
  SimScenePreview coarse(testModel(), config);
  const nlohmann::json g = nlohmann::json::parse(coarse.geometryJson(sim::sceneToJson(sceneOf(sim::SceneKind::Complex, 4))));
  for (const auto& o : g["objects"]) {
    EXPECT_LE(o["mesh"]["triangles"].size() / 3, 40u) << o["id"];
    EXPECT_GE(o["mesh"]["triangles"].size() / 3, 4u) << o["id"];  // still a solid, not nothing
  }
}

TEST(SimScenePreview, TheCameraIsAnEpisodesFirstView) {
  const sim::Scene scene = sceneOf(sim::SceneKind::Complex, 3);
  const nlohmann::json g = nlohmann::json::parse(preview().geometryJson(sim::sceneToJson(scene)));
  const core::StepSnapshot first = firstStepOf(scene, 3);
  expectSamePose(poseOf(g["camera"]["T_W_C"]), first.T_W_C);
  EXPECT_NEAR(g["camera"]["base"]["x_m"].get<double>(), first.base_W.x_m, 1e-12);
  EXPECT_NEAR(g["camera"]["base"]["yaw_rad"].get<double>(), first.base_W.yaw_rad, 1e-12);
}

TEST(SimScenePreview, TheCameraIsTheFirstViewOfTheRunnerItIsConfiguredWith) {
  SimScenePreviewConfig config;
  config.runner.start_distance_m = 3.1;
  SimScenePreview far(testModel(), config);
  const sim::Scene scene = sceneOf(sim::SceneKind::Simple, 6);
  const nlohmann::json g = nlohmann::json::parse(far.geometryJson(sim::sceneToJson(scene)));
  const Eigen::Isometry3d T = poseOf(g["camera"]["T_W_C"]);
  expectSamePose(T, firstStepOf(scene, 6, config.runner).T_W_C);
  const Eigen::Vector2d base(g["camera"]["base"]["x_m"].get<double>(), g["camera"]["base"]["y_m"].get<double>());
  EXPECT_NEAR((base - scene.target_rough_box.center().head<2>()).norm(), 3.1, 1e-9);
  // The default preview stands elsewhere: the setting reaches the camera.
  const nlohmann::json near = nlohmann::json::parse(preview().geometryJson(sim::sceneToJson(scene)));
  EXPECT_GT((poseOf(near["camera"]["T_W_C"]).translation() - T.translation()).norm(), 1.0);
  config.runner.start_distance_m = 0.2;
  EXPECT_THROW(SimScenePreview(testModel(), config), std::invalid_argument);
}

struct TargetPixel {
  nlohmann::json scene;
  nlohmann::json geometry;
  server::PreviewPixel pixel;
};

// The pixel of a w x h picture where the target's centre projects through the returned camera.
TargetPixel targetPixel(const sim::Scene& scene, int w, int h) {
  TargetPixel t;
  t.scene = sim::sceneToJson(scene);
  t.geometry = nlohmann::json::parse(preview().geometryJson(t.scene));
  const auto& target = t.geometry["objects"][std::size_t(scene.target_index)];
  const Eigen::Vector2d uv = project(t.geometry["camera"], vec3(target["center_m"]), w, h);
  t.pixel = {int(std::lround(uv.x())), int(std::lround(uv.y())), w, h};
  return t;
}

bool looksRed(const Eigen::Vector3i& rgb) { return rgb[0] > 2 * rgb[1] && rgb[0] > 2 * rgb[2]; }

TEST(SimScenePreview, APickWhereTheTargetsCentreProjectsIsTheTargetAndLooksRed) {
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{200, 300}})
    for (const auto& [kind, seed] : {std::pair{sim::SceneKind::Simple, 1u}, std::pair{sim::SceneKind::Simple, 2u},
                                     std::pair{sim::SceneKind::Complex, 1u}}) {
      const sim::Scene scene = sceneOf(kind, seed);
      const TargetPixel t = targetPixel(scene, w, h);
      const nlohmann::json hit = preview().pick(t.scene, t.pixel);
      EXPECT_EQ(hit["object_index"], scene.target_index) << "seed " << seed << " " << hit;
      EXPECT_EQ(hit["id"], scene.objects[std::size_t(scene.target_index)].model_id);
      EXPECT_EQ(hit["is_target"], true);
      EXPECT_EQ(hit["surface"], "object");
      // The hit lies on the target's surface, within its bounds.
      const core::Aabb truth = sim::objectWorldAabb(scene, std::size_t(scene.target_index));
      EXPECT_TRUE(truth.inflated(Eigen::Vector3d::Constant(1e-6)).contains(vec3(hit["point_m"]))) << hit;
      const Image color = decodeRgbPng(preview().cameraPng(t.scene, "color", w, h));
      EXPECT_TRUE(looksRed(color.at(t.pixel.u_px, t.pixel.v_px))) << "seed " << seed << " " << w << "x" << h;
    }
}

TEST(SimScenePreview, AnObjectInFrontOfTheTargetIsWhatThePickSees) {
  // Complex seed 3 stands the cracker box between the start and the target's centre (the
  // generator hides targets on purpose): the nearest hit is the box, as the picture shows.
  const sim::Scene scene = sceneOf(sim::SceneKind::Complex, 3);
  const TargetPixel t = targetPixel(scene, 640, 480);
  const nlohmann::json hit = preview().pick(t.scene, t.pixel);
  ASSERT_FALSE(hit["object_index"].is_null()) << hit;
  const auto k = hit["object_index"].get<std::size_t>();
  EXPECT_NE(k, std::size_t(scene.target_index));
  EXPECT_EQ(hit["is_target"], false);
  EXPECT_TRUE(sim::objectWorldAabb(scene, k).inflated(Eigen::Vector3d::Constant(1e-6)).contains(vec3(hit["point_m"])));
  const Eigen::Vector3d eye = poseOf(t.geometry["camera"]["T_W_C"]).translation();
  const Eigen::Vector3d centre = vec3(t.geometry["objects"][std::size_t(scene.target_index)]["center_m"]);
  EXPECT_LT((vec3(hit["point_m"]) - eye).norm(), (centre - eye).norm());
  const Image color = decodeRgbPng(preview().cameraPng(t.scene, "color", 640, 480));
  EXPECT_FALSE(looksRed(color.at(t.pixel.u_px, t.pixel.v_px)));
}

TEST(SimScenePreview, APixelLookingUpSeesNothingAndOneOnTheFloorSeesTheFloor) {
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Complex, 3));
  const nlohmann::json g = nlohmann::json::parse(preview().geometryJson(s));
  const Eigen::Isometry3d T = poseOf(g["camera"]["T_W_C"]);
  const auto& k = g["camera"]["intrinsics"];
  // The top row's middle pixel of a 640x480 picture looks above the horizon (the camera's
  // vertical half-angle exceeds its tilt): camera row (0 + 0.5) * 240 / 480 - 0.5.
  const double row = 0.5 * 240.0 / 480.0 - 0.5;
  const Eigen::Vector3d up = T.linear() * Eigen::Vector3d(0.0, (row - k["cy_px"].get<double>()) / k["fy_px"].get<double>(), 1.0);
  ASSERT_GT(up.z(), 0.0);
  const nlohmann::json sky = preview().pick(s, {320, 0, 640, 480});
  EXPECT_TRUE(sky["object_index"].is_null()) << sky;
  EXPECT_TRUE(sky["id"].is_null());
  EXPECT_TRUE(sky["point_m"].is_null());
  EXPECT_TRUE(sky["surface"].is_null());
  EXPECT_EQ(sky["is_target"], false);
  // The bottom corner looks down in front of the robot, short of the table.
  const nlohmann::json floor = preview().pick(s, {0, 479, 640, 480});
  EXPECT_EQ(floor["surface"], "floor") << floor;
  EXPECT_TRUE(floor["object_index"].is_null());
  EXPECT_NEAR(vec3(floor["point_m"]).z(), 0.0, 1e-9);
}

TEST(SimScenePreview, PicturesArePngsOfTheAskedSizeAndTheSameSceneGivesTheSameBytes) {
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Complex, 3));
  SimScenePreview other(testModel());
  for (const std::string image : {"color", "depth"})
    for (const auto& [w, h] : {std::pair{640, 480}, std::pair{16, 1080}, std::pair{333, 97}}) {
      const std::vector<std::uint8_t> png = preview().cameraPng(s, image, w, h);
      const Image img = decodeRgbPng(png);
      EXPECT_EQ(img.width, w) << image;
      EXPECT_EQ(img.height, h) << image;
      std::set<std::array<int, 3>> colours;
      for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) colours.insert({img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]});
      EXPECT_GT(colours.size(), 4u) << image << " " << w << "x" << h;
      EXPECT_EQ(preview().cameraPng(s, image, w, h), png) << image;
      EXPECT_EQ(other.cameraPng(s, image, w, h), png) << image << " from a second preview";
    }
  EXPECT_EQ(other.geometryJson(s), preview().geometryJson(s));
}

TEST(SimScenePreview, PicturesAskedFromManyThreadsAreAllTheSame) {
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Simple, 2));
  const std::vector<std::uint8_t> expected = preview().cameraPng(s, "color", 160, 120);
  std::vector<std::vector<std::uint8_t>> got(6);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] { got[i] = preview().cameraPng(s, i % 2 ? "depth" : "color", 160, 120); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < got.size(); i += 2) EXPECT_EQ(got[i], expected);
  for (std::size_t i = 1; i < got.size(); i += 2) EXPECT_EQ(got[i], got[1]);
}

void expectApiError(const std::function<void()>& f, int status, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const server::ApiError& e) {
    EXPECT_EQ(e.status(), status) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(SimScenePreview, BadInputIs422NamingTheFieldAndNoRobotModelIs503) {
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Simple, 2));
  nlohmann::json broken = s;
  broken["objects"][0]["id"] = "999_nothing";
  expectApiError([&] { (void)preview().geometryJson(broken); }, 422, "scene");
  expectApiError([&] { (void)preview().geometryJson({{"kind", "simple"}}); }, 422, "scene");
  expectApiError([&] { (void)preview().cameraPng(s, "tsdf", 64, 64); }, 422, "image");
  expectApiError([&] { (void)preview().cameraPng(s, "color", 15, 64); }, 422, "w");
  expectApiError([&] { (void)preview().pick(s, {64, 0, 64, 64}); }, 422, "u");
  expectApiError([&] { (void)preview().pick(s, {0, -1, 64, 64}); }, 422, "v");
  int calls = 0;
  SimScenePreview later([&]() -> std::shared_ptr<const robot::TiagoModel> {
    if (++calls == 1) throw std::runtime_error("no URDF here");
    return experiments::test::model();
  });
  expectApiError([&] { (void)later.geometryJson(s); }, 503, "");
  EXPECT_NO_THROW((void)later.geometryJson(s));  // asked again once it is there
  EXPECT_EQ(calls, 2);
  EXPECT_THROW(SimScenePreview(nullptr), std::invalid_argument);
  SimScenePreviewConfig bad;
  bad.max_pending = 0;
  EXPECT_THROW(SimScenePreview(testModel(), bad), std::invalid_argument);
}

TEST(SimScenePreview, AFullQueueOfPicturesIs503) {
  SimScenePreviewConfig config;
  config.max_pending = 1;
  SimScenePreview p(testModel(), config);
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Complex, 5));
  (void)p.geometryJson(s);  // the scene is kept: what holds the slot is drawing
  const std::string refusal = refusalWhileBusy(
      [&] { return p.pending(); }, [&](int) { (void)p.cameraPng(s, "color", 1920, 1080); },
      [&] { (void)p.cameraPng(s, "depth", 64, 48); });
  EXPECT_EQ(refusal, "preview busy: 1 pictures under way; try again");
  EXPECT_EQ(p.pending(), 0u);
}

TEST(SimScenePreview, Timings) {
  const nlohmann::json s = sim::sceneToJson(sceneOf(sim::SceneKind::Complex, 5));
  SimScenePreview fresh(testModel());
  const double cold_ms = millisecondsPerCall(1, [&] { (void)fresh.geometryJson(s); });
  const double geometry_ms = millisecondsPerCall(20, [&] { (void)fresh.geometryJson(s); });
  const double color_ms = millisecondsPerCall(10, [&] { (void)fresh.cameraPng(s, "color", 640, 480); });
  const double depth_ms = millisecondsPerCall(10, [&] { (void)fresh.cameraPng(s, "depth", 640, 480); });
  int u = 0;
  const double pick_ms = millisecondsPerCall(200, [&] { (void)fresh.pick(s, {(u += 37) % 640, 240, 640, 480}); });
  const std::size_t bytes = fresh.geometryJson(s).size();
  std::cout << "scene preview (complex seed 5): geometry first " << cold_ms << " ms (" << bytes
            << " bytes), cached " << geometry_ms << " ms; camera color 640x480 " << color_ms
            << " ms; depth 640x480 " << depth_ms << " ms; pick " << pick_ms << " ms\n";
  EXPECT_GT(bytes, 0u);
}

}  // namespace
}  // namespace apm::app
