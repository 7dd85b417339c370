#pragma once
// Offscreen depth camera: renders metric depth of triangle meshes with OSMesa
// (software rasteriser: no display, no GPU). A renderer must be used by one thread at a time,
// but may move between threads (made on one, used on another): each call makes its context
// current and releases it on return, so it is current nowhere between calls, and several
// renderers may share a thread. Backface culling is off (scenes may be
// seen from inside). Precision: a 24-bit depth buffer, linearised in double; its quantisation
// step is about z^2 / (near_m * 2^24), i.e. 0.03 mm at 5 m and 0.5 mm at 20 m with near 0.05 m
// (measured max error vs. analytic surfaces within 5 m: < 0.1 mm).
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/camera.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::sim {

class DepthRenderer {
 public:
  // Throws std::invalid_argument for a bad camera config, std::runtime_error if OSMesa fails.
  explicit DepthRenderer(const core::CameraConfig& camera);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // Replaces the static world geometry (vertices in the world frame), uploaded once to the GL
  // context. Throws std::invalid_argument for a triangle index out of range.
  void setScene(const core::TriangleMesh& mesh_W);
  // Depth along the optical z axis in metres; 0 where nothing lies within [near_m, far_m].
  // T_W_C maps optical-frame points (z forward, x right, y down) to world points. Pixel (u, v)
  // is the depth of the first surface along the ray through its centre (row 0 at the top);
  // geometry nearer than near_m is clipped away (what lies behind it shows).
  [[nodiscard]] core::DepthImage render(const Eigen::Isometry3d& T_W_C);

  [[nodiscard]] const core::CameraConfig& camera() const { return camera_; }

 private:
  struct Impl;
  core::CameraConfig camera_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apm::sim
