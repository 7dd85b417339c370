#pragma once
// The port the server draws an episode's steps through: apps/ implements it over the simulator
// (OSMesa); server/ knows only this. A render is a PNG of one step in one view:
//   overview  table, objects, obstacles, the robot and the path it has driven so far
//   tsdf      the target TSDF as it stood after that step, voxels coloured by value
//   ig        the candidate views along the step's paths, coloured by information gain
//   paths     the candidate paths coloured by utility, the chosen one highlighted, stable grasps
//   depth     the head camera's depth image at that step, colour-mapped
// A surface is the target TSDF's zero level after one step as a triangle mesh (the 3D view).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/api_error.hpp"

namespace apm::server {

// The views, in the order the API document lists them.
[[nodiscard]] inline const std::vector<std::string>& renderViews() {
  static const std::vector<std::string> views{"overview", "tsdf", "ig", "paths", "depth"};
  return views;
}

// Image size bounds (pixels) every renderer accepts, and the default size.
struct RenderSizeLimits {
  static constexpr int kMinWidth = 16;
  static constexpr int kMaxWidth = 1920;
  static constexpr int kMinHeight = 16;
  static constexpr int kMaxHeight = 1080;
  static constexpr int kDefaultWidth = 640;
  static constexpr int kDefaultHeight = 480;
};

// One step of one episode: what both a picture and a surface are made from.
struct StepInput {
  std::string episode_id;   // lets a renderer keep per-episode state (e.g. a TSDF rebuilt so far)
  nlohmann::json request;   // the episode's request: {scene, target?, policy, criterion, seed}
  nlohmann::json result;    // the episode record so far (its config: camera, TSDF, ...)
  std::vector<std::shared_ptr<const std::string>> snapshots;  // JSON texts, in step order
  std::size_t step = 0;     // index into snapshots
};

struct RenderInput : StepInput {
  std::string view;         // one of renderViews()
  int width_px = RenderSizeLimits::kDefaultWidth;
  int height_px = RenderSizeLimits::kDefaultHeight;
};

// The target TSDF's zero-level surface after a step, in the world frame: flat arrays, three
// numbers per vertex or triangle, so they go to the browser as they are.
struct StepSurface {
  double voxel_size_m = 0.0;           // the TSDF's voxel edge
  std::vector<float> vertices_m;       // x, y, z per vertex
  std::vector<float> normals;          // unit, per vertex, pointing to free space
  std::vector<std::uint32_t> triangles;  // vertex indices, counter-clockwise seen from outside
  [[nodiscard]] std::size_t vertexCount() const { return vertices_m.size() / 3; }
  [[nodiscard]] std::size_t triangleCount() const { return triangles.size() / 3; }
};

class StepRenderer {
 public:
  virtual ~StepRenderer() = default;
  // The PNG bytes. Throws ApiError: 422 naming "view", "w", "h" or "step" for an unknown view, a
  // size outside RenderSizeLimits or a step past the snapshots; 503 when too many renders wait.
  // Thread-safe.
  [[nodiscard]] virtual std::vector<std::uint8_t> renderPng(const RenderInput& input) = 0;
  // The surface after input.step (empty when nothing of the target is observed yet). Throws
  // ApiError: 422 naming "step" for a step past the snapshots; 503 when too many renders wait.
  // Thread-safe.
  [[nodiscard]] virtual StepSurface surface(const StepInput& input) = 0;
};

// "<name> must be in [lo, hi]" (built by append: GCC 12 warns falsely on literal + temporary).
[[nodiscard]] inline std::string rangeMessage(const char* name, long long lo, long long hi) {
  return std::string(name).append(" must be in [").append(std::to_string(lo)).append(", ")
      .append(std::to_string(hi)).append("]");
}

// The check every surface makes first (ApiError 422 naming "step").
inline void checkStepInput(const StepInput& input) {
  if (input.step >= input.snapshots.size())
    throw ApiError(422, "out_of_range",
                   rangeMessage("step", 0, static_cast<long long>(input.snapshots.size()) - 1),
                   "step");
}

// The checks every renderer makes first (ApiError 422 naming the field).
inline void checkRenderInput(const RenderInput& input) {
  const auto& views = renderViews();
  if (std::find(views.begin(), views.end(), input.view) == views.end())
    throw ApiError(422, "out_of_range",
                   std::string("unknown view '").append(input.view).append(
                       "' (overview, tsdf, ig, paths, depth)"),
                   "view");
  using L = RenderSizeLimits;
  if (input.width_px < L::kMinWidth || input.width_px > L::kMaxWidth)
    throw ApiError(422, "out_of_range", rangeMessage("w", L::kMinWidth, L::kMaxWidth), "w");
  if (input.height_px < L::kMinHeight || input.height_px > L::kMaxHeight)
    throw ApiError(422, "out_of_range", rangeMessage("h", L::kMinHeight, L::kMaxHeight), "h");
  checkStepInput(input);
}

}  // namespace apm::server
