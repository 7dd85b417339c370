#pragma once
// Offscreen colour camera for pictures (the server's renders), with OSMesa like DepthRenderer:
// flat-shaded triangles, lines and points from a virtual pinhole camera, into an RGB8 image of
// any size up to OSMesa's maximum (the buffer follows each call's intrinsics).
// Shading is done on the CPU once per triangle (shadeMesh), so a draw list can be built once and
// drawn from many cameras; the picture is a pure function of its inputs (same bytes every time).
// A renderer belongs to the thread that made it: render() from another thread throws
// std::logic_error, so GL is never touched off its thread by mistake.
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/camera.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::sim {

// Three vertices and one colour per triangle (RGB in [0, 1]), already shaded.
struct ShadedTriangles {
  std::vector<Eigen::Vector3f> vertices_W;  // 3 per triangle
  std::vector<Eigen::Vector3f> rgb;         // 1 per triangle
};

// A world-fixed light: flat shading ambient + diffuse * |n . l| (two-sided: no culling).
struct FlatLight {
  Eigen::Vector3d direction_W{0.35, 0.25, 1.0};  // towards the light, need not be unit
  double ambient = 0.4;
  double diffuse = 0.6;
};

// Appends mesh_W's triangles in colour rgb, lit by light.
void shadeMesh(const core::TriangleMesh& mesh_W, const Eigen::Vector3f& rgb, ShadedTriangles& out,
               const FlatLight& light = FlatLight{});

// Line segments (two vertices each) of one width.
struct LineBatch {
  std::vector<Eigen::Vector3f> vertices_W;  // 2 per segment
  std::vector<Eigen::Vector3f> rgb;         // 1 per vertex
  float width_px = 2.0f;
  bool on_top = false;  // drawn without the depth test (always visible)
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3f& color);
};

// Square points of one size in pixels.
struct PointBatch {
  std::vector<Eigen::Vector3f> vertices_W;
  std::vector<Eigen::Vector3f> rgb;  // 1 per point
  float size_px = 6.0f;
  bool on_top = false;
  void add(const Eigen::Vector3d& p, const Eigen::Vector3f& color);
};

struct DrawList {
  Eigen::Vector3f background{0.93f, 0.94f, 0.96f};
  std::vector<std::shared_ptr<const ShadedTriangles>> triangles;
  std::vector<LineBatch> lines;
  std::vector<PointBatch> points;
};

// Row-major RGB8, top row first.
struct RgbImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;
};

class ColorRenderer {
 public:
  // Throws std::runtime_error if OSMesa fails.
  ColorRenderer();
  ~ColorRenderer();
  ColorRenderer(const ColorRenderer&) = delete;
  ColorRenderer& operator=(const ColorRenderer&) = delete;

  // The picture from T_W_C (optical frame, as DepthRenderer) with the camera's intrinsics and
  // clip planes. Throws std::invalid_argument for a bad camera or an image larger than OSMesa
  // allows, std::logic_error off the owning thread, std::runtime_error if GL fails.
  [[nodiscard]] RgbImage render(const core::CameraConfig& camera, const Eigen::Isometry3d& T_W_C,
                                const DrawList& draw);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::thread::id owner_;
};

// The pinhole camera with a horizontal field of view fov_rad over width x height pixels
// (square pixels, principal point at the centre).
[[nodiscard]] core::CameraIntrinsics intrinsicsForFov(int width_px, int height_px, double fov_rad);

}  // namespace apm::sim
