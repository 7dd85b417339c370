#pragma once
// Pinhole camera model and metric depth images.
//
// Conventions (shared by the renderer, the TSDF and the IG ray caster):
//  - optical frame: z forward, x right, y down;
//  - pixel (u, v) is column u, row v, row 0 at the top; its centre looks along
//    ((u - cx) / fx, (v - cy) / fy, 1), so integer coordinates are pixel centres;
//  - depth is the z coordinate in the optical frame (not the ray length), in metres;
//    0 marks "no return" (beyond the far plane, or nothing hit).
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apm::core {

struct CameraIntrinsics {
  int width_px = 320;   // reference head camera in simulation
  int height_px = 240;
  double fx_px = 230.5;
  double fy_px = 230.5;
  double cx_px = 160.0;
  double cy_px = 120.0;

  // Direction of pixel (u, v) in the optical frame, with z = 1.
  [[nodiscard]] Eigen::Vector3d pixelRay(double u, double v) const {
    return {(u - cx_px) / fx_px, (v - cy_px) / fy_px, 1.0};
  }
  // Empty string when usable, otherwise what is wrong (field named).
  [[nodiscard]] std::string validate() const;
  bool operator==(const CameraIntrinsics&) const = default;
};

struct CameraConfig {
  CameraIntrinsics intrinsics;
  double near_m = 0.05;  // reference clip distance
  double far_m = 5.0;
  [[nodiscard]] std::string validate() const;
  bool operator==(const CameraConfig&) const = default;
};

struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> depth_m;  // row-major, width_px * height_px

  DepthImage() = default;
  DepthImage(int width, int height)
      : width_px(width), height_px(height),
        depth_m(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f) {}

  [[nodiscard]] float at(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width_px) +
                   static_cast<std::size_t>(u)];
  }
  float& at(int u, int v) {
    return depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width_px) +
                   static_cast<std::size_t>(u)];
  }
};

}  // namespace apm::core
