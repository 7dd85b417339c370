#pragma once
// Offscreen depth camera: renders metric depth of triangle meshes with OSMesa
// (software rasteriser: no display, no GPU). One renderer per thread.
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

  // Replaces the static world geometry (vertices in the world frame).
  void setScene(const core::TriangleMesh& mesh_W);
  // Depth along the optical z axis in metres; 0 where nothing lies within [near_m, far_m].
  // T_W_C maps optical-frame points (z forward, x right, y down) to world points.
  [[nodiscard]] core::DepthImage render(const Eigen::Isometry3d& T_W_C);

  [[nodiscard]] const core::CameraConfig& camera() const { return camera_; }

 private:
  struct Impl;
  core::CameraConfig camera_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apm::sim
