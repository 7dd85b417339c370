#pragma once
// What SimStepRenderer draws, apart from its thread: an episode read back from its request and
// record (the scene, the rough target, the camera, the TSDF config, where the TSDF was cleared),
// a step read back from its snapshot text, the TSDF rebuilt up to a step and its surface, and the
// five pictures.
// Everything here runs on the render thread (it touches GL through the renderers it is given).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/server/step_renderer.hpp"
#include "apm/sim/color_renderer.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"

namespace apm::app::render {

// The episode as the renderer needs it (parsed once per episode).
struct EpisodeModel {
  std::string key;  // what it was parsed from (request and config), to notice a changed episode
  std::uint64_t serial = 0;  // unique per parse (which scene a depth renderer holds)
  sim::Scene scene;  // target_index: the object the rough target picks
  core::Aabb rough_W;
  core::CameraConfig camera;        // the head camera the episode ran with
  core::TsdfVolumeConfig tsdf;      // the policy's target TSDF
  // Steps after which the policy cleared the target's TSDF (tsdfClearedAfter; it grows with the
  // record, so it is read again for every render).
  std::vector<std::size_t> tsdf_cleared_after;
  std::shared_ptr<const sim::ShadedTriangles> world;       // floor, table, obstacles, objects
  std::shared_ptr<const sim::ShadedTriangles> table_only;  // context for the TSDF view
  core::TriangleMesh depth_mesh;  // what the head camera sees (sim::sceneWorldMesh)
};

// Throws ApiError 422 naming "scene", "target" or "result" for a request or record it cannot read.
[[nodiscard]] EpisodeModel parseEpisode(const server::StepInput& input);
// The steps after which the policy cleared the target's TSDF: every attempt that the episode's
// criterion judged neither a success nor an IK failure (the episode loop's rule). 422 "result".
[[nodiscard]] std::vector<std::size_t> tsdfClearedAfter(const server::StepInput& input);
// What parseEpisode read the episode from; a different key is a different episode.
[[nodiscard]] std::string episodeKey(const server::StepInput& input);

struct StepPath {
  std::vector<Eigen::Vector2d> points_W;
  std::vector<Eigen::Isometry3d> view_poses_W;
  std::vector<double> view_ig;
  double utility = 0.0;
};

struct StepGrasp {
  Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
  bool stable = false;
};

// The parts of a snapshot the pictures use.
struct Step {
  core::Pose2 base_W;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  std::vector<StepPath> paths;
  int chosen_path = -1;
  std::vector<StepGrasp> grasps;
};

// Throws ApiError 422 naming "step" for a snapshot it cannot read.
[[nodiscard]] Step parseStep(const std::string& snapshot_text);

// The target TSDF after some step, rebuilt from the episode's own camera poses: each step's
// depth image rendered again over the scene and integrated with the episode's TSDF config,
// cleared where the policy cleared it. Depth noise is not reproduced (the runner's default has
// none, and then this is the policy's grid up to the rounding of the logged poses); with noise
// on, it is the noiseless reconstruction from the same poses.
class TsdfRebuild {
 public:
  // The volume after `step`, integrating only the steps not yet in it when the poses it holds
  // are the first poses of `poses` (stepping forward is incremental); otherwise from the last
  // clearing at or before `step`.
  const core::TsdfVolume& upTo(const EpisodeModel& episode, const std::vector<Eigen::Isometry3d>& poses,
                               std::size_t step, sim::DepthRenderer& depth);
  [[nodiscard]] std::size_t integratedViews() const { return integrated_total_; }
  // Changes whenever the volume does (rebuilt or integrated into); 0 before the first upTo.
  [[nodiscard]] std::uint64_t generation() const { return generation_; }

 private:
  std::optional<core::TsdfVolume> volume_;
  std::uint64_t generation_ = 0;
  std::size_t segment_start_ = 0;          // first step in the volume (after a clearing)
  std::vector<Eigen::Isometry3d> poses_;  // every step's pose up to the last one in the volume
  std::size_t integrated_total_ = 0;       // depth images integrated over the object's lifetime
};

// The volume's zero-level surface (core::extractSurfaceMesh, surface nets) as the port hands it
// out: vertices no triangle uses are left out; a vertex's normal is the area-weighted mean of its
// triangles' normals (outward, as the triangles wind), or the TSDF's gradient where those cancel.
[[nodiscard]] server::StepSurface surfaceOf(const core::TsdfVolume& volume);

// The render thread's tools: one colour renderer and the head camera's depth renderer.
struct Renderers {
  sim::ColorRenderer color;
  std::unique_ptr<sim::DepthRenderer> depth;  // for the camera and scene below
  core::CameraConfig depth_camera;
  std::uint64_t depth_scene = 0;  // serial of the EpisodeModel whose mesh it holds

  sim::DepthRenderer& depthFor(const EpisodeModel& episode);
};

// The virtual camera of the overview (also used by tests to find where things project).
[[nodiscard]] core::CameraConfig overviewCamera(int width_px, int height_px);
[[nodiscard]] Eigen::Isometry3d overviewPose(const EpisodeModel& episode);

// One picture as RGB8 of the asked size.
[[nodiscard]] sim::RgbImage drawOverview(Renderers& r, const EpisodeModel& e, const std::vector<Step>& steps,
                                         std::size_t step, int w, int h);
[[nodiscard]] sim::RgbImage drawTsdf(Renderers& r, const EpisodeModel& e, const core::TsdfVolume& tsdf,
                                     const Step& step, int w, int h);
[[nodiscard]] sim::RgbImage drawIg(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h);
[[nodiscard]] sim::RgbImage drawPaths(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h);
[[nodiscard]] sim::RgbImage drawDepth(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h);

// Colours the pictures use (RGB in [0, 1]).
inline const Eigen::Vector3f kTargetColor{0.90f, 0.08f, 0.08f};
// t in [0, 1] -> a perceptually ordered map (dark blue, teal, green, yellow).
[[nodiscard]] Eigen::Vector3f sequentialColor(double t);

}  // namespace apm::app::render
