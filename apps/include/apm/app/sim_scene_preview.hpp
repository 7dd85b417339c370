#pragma once
// The server's scene preview in the internal simulator (server::ScenePreview): a scene's geometry,
// its head camera's colour and depth pictures (OSMesa) and what a pixel of them shows (a ray cast
// against the true meshes). The camera is where an episode's first view puts it
// (experiments::firstView, what the runner starts every episode from): the base at the runner's
// start distance from the rough target along the scene's start bearing and facing it, the nominal
// torso, the head pointed at the rough target's centre.
//
// Threads: OSMesa contexts belong to a thread, so pictures are drawn on one render thread that
// owns all GL state (callers wait; at most max_pending pictures wait or run, one more is 503).
// Geometry and picks need no GL and run on the caller's thread. Per scene (the last few, keyed by
// the scene's JSON text) the preview keeps the world meshes, the camera and the geometry text.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "apm/core/camera.hpp"
#include "apm/experiments/episode_runner.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/server/scene_preview.hpp"

namespace apm::app {

class GlJobThread;

struct SimScenePreviewConfig {
  std::size_t max_pending = 8;            // pictures queued or drawn; one more -> 503
  std::size_t cached_scenes = 8;          // scenes whose meshes, camera and geometry are kept (LRU)
  std::size_t max_object_triangles = 3000;  // per object in the geometry; finer: vertex-clustered
  // The runner whose first view the camera shows (experiments::firstView: its start distance,
  // the robot's nominal torso); the server's runner has the default configuration.
  experiments::EpisodeRunnerConfig runner;
  core::CameraConfig camera;              // the episodes' head camera (320x240, fx = fy = 230.5)
  double color_far_m = 30.0;              // the colour picture's far plane (depth keeps camera.far_m)
  [[nodiscard]] std::string validate() const;
};

// Where the robot model comes from: called until it returns one (an exception or null: 503 with
// its message), then kept.
using RobotModelSource = std::function<std::shared_ptr<const robot::TiagoModel>()>;

class SimScenePreview final : public server::ScenePreview {
 public:
  // Starts the render thread (its GL contexts are made there). Throws std::invalid_argument for
  // a bad config or no model source, std::runtime_error if OSMesa cannot make a context.
  explicit SimScenePreview(RobotModelSource model, SimScenePreviewConfig config = {});
  ~SimScenePreview() override;  // refuses what still waits (503) and joins the thread
  SimScenePreview(const SimScenePreview&) = delete;
  SimScenePreview& operator=(const SimScenePreview&) = delete;

  [[nodiscard]] std::string geometryJson(const nlohmann::json& scene) override;
  [[nodiscard]] std::vector<std::uint8_t> cameraPng(const nlohmann::json& scene, const std::string& image,
                                                    int width_px, int height_px) override;
  [[nodiscard]] nlohmann::json pick(const nlohmann::json& scene, const server::PreviewPixel& pixel) override;

  [[nodiscard]] std::size_t pending() const;  // pictures queued or drawing

  struct Model;  // one scene as the preview keeps it (sim_scene_preview.cpp)

 private:
  struct Worker;
  [[nodiscard]] std::shared_ptr<const robot::TiagoModel> robotModel();
  [[nodiscard]] std::shared_ptr<const Model> model(const nlohmann::json& scene);

  RobotModelSource model_source_;
  SimScenePreviewConfig config_;
  std::mutex model_mutex_;  // the robot model and the scene cache
  std::shared_ptr<const robot::TiagoModel> robot_;
  std::list<std::shared_ptr<const Model>> cache_;  // most recent first
  std::unique_ptr<Worker> worker_;  // made, used and destroyed on the render thread only
  std::unique_ptr<GlJobThread> thread_;
};

}  // namespace apm::app
