#pragma once
// The port the server shows a scene through before any episode exists, so a person can pick the
// target: apps/ implements it over the simulator; server/ knows only this. For one scene (the
// scene file JSON, as GET /api/scenes/{id} returns it under "scene"):
//   geometry   table, objects (world meshes, footprints, bounds), obstacles, the robot's start
//              and the head camera of the episode's first view, as JSON text
//   camera     that head camera's view as a PNG: "color" (the scene drawn) or "depth"
//              (colour-mapped depth)
//   pick       what one pixel of that view shows (the nearest surface along its ray)
// A picture of w x h pixels always covers the head camera's whole field of view: its focal
// lengths and principal point are the camera's scaled by w / width_px and h / height_px, so
// pixel (u, v) looks where camera pixel ((u + 0.5) * width_px / w - 0.5, (v + 0.5) *
// height_px / h - 0.5) does (pixel centres at integer coordinates, as core/camera.hpp).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/step_renderer.hpp"

namespace apm::server {

// The pictures of the head camera, in the order the API document lists them.
[[nodiscard]] inline const std::vector<std::string>& previewImages() {
  static const std::vector<std::string> images{"color", "depth"};
  return images;
}

// One pixel of a picture of width_px x height_px (sizes within RenderSizeLimits).
struct PreviewPixel {
  int u_px = 0;  // column, in [0, width_px)
  int v_px = 0;  // row, in [0, height_px), row 0 at the top
  int width_px = RenderSizeLimits::kDefaultWidth;
  int height_px = RenderSizeLimits::kDefaultHeight;
};

class ScenePreview {
 public:
  virtual ~ScenePreview() = default;
  // Every method is thread-safe and throws ApiError: 422 naming "scene" for a scene it cannot
  // read (and the fields below for bad arguments), 503 while what it needs (the robot model)
  // is not available or too many pictures wait.

  // The geometry document, as JSON text (the implementation may keep it per scene).
  [[nodiscard]] virtual std::string geometryJson(const nlohmann::json& scene) = 0;
  // image: one of previewImages() (422 "image"); size within RenderSizeLimits (422 "w", "h").
  [[nodiscard]] virtual std::vector<std::uint8_t> cameraPng(const nlohmann::json& scene,
                                                            const std::string& image,
                                                            int width_px, int height_px) = 0;
  // {"object_index", "id", "point_m", "is_target", "surface"} (422 "u", "v", "w", "h").
  [[nodiscard]] virtual nlohmann::json pick(const nlohmann::json& scene,
                                            const PreviewPixel& pixel) = 0;
};

// The size checks every implementation makes first (ApiError 422 naming "w" or "h").
inline void checkPreviewSize(int width_px, int height_px) {
  using L = RenderSizeLimits;
  if (width_px < L::kMinWidth || width_px > L::kMaxWidth)
    throw ApiError(422, "out_of_range", rangeMessage("w", L::kMinWidth, L::kMaxWidth), "w");
  if (height_px < L::kMinHeight || height_px > L::kMaxHeight)
    throw ApiError(422, "out_of_range", rangeMessage("h", L::kMinHeight, L::kMaxHeight), "h");
}

inline void checkPreviewImage(const std::string& image) {
  const auto& images = previewImages();
  if (std::find(images.begin(), images.end(), image) == images.end())
    throw ApiError(422, "out_of_range",
                   std::string("unknown image '").append(image).append("' (color, depth)"), "image");
}

// The size, then the pixel inside it (422 naming "u" or "v").
inline void checkPreviewPixel(const PreviewPixel& p) {
  checkPreviewSize(p.width_px, p.height_px);
  if (p.u_px < 0 || p.u_px >= p.width_px)
    throw ApiError(422, "out_of_range", rangeMessage("u", 0, p.width_px - 1), "u");
  if (p.v_px < 0 || p.v_px >= p.height_px)
    throw ApiError(422, "out_of_range", rangeMessage("v", 0, p.height_px - 1), "v");
}

}  // namespace apm::server
