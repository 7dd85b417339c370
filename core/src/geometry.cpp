#include <cmath>
#include <numbers>
#include <sstream>

#include "apm/core/camera.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::core {

double wrapAngle(double angle_rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad + std::numbers::pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - std::numbers::pi;
}

std::string CameraIntrinsics::validate() const {
  std::ostringstream err;
  if (width_px <= 0 || width_px > 8192) err << "width_px must be in [1, 8192]; ";
  if (height_px <= 0 || height_px > 8192) err << "height_px must be in [1, 8192]; ";
  if (!(fx_px > 0.0) || !std::isfinite(fx_px)) err << "fx_px must be positive; ";
  if (!(fy_px > 0.0) || !std::isfinite(fy_px)) err << "fy_px must be positive; ";
  if (!std::isfinite(cx_px)) err << "cx_px must be finite; ";
  if (!std::isfinite(cy_px)) err << "cy_px must be finite; ";
  return err.str();
}

std::string CameraConfig::validate() const {
  std::string err = intrinsics.validate();
  if (!(near_m > 0.0) || !std::isfinite(near_m)) err += "near_m must be positive; ";
  if (!(far_m > near_m) || !std::isfinite(far_m)) err += "far_m must exceed near_m; ";
  return err;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3d& T) const {
  TriangleMesh out;
  out.triangles = triangles;
  out.vertices.reserve(vertices.size());
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const auto& v : vertices) out.vertices.push_back(Tf * v);
  return out;
}

}  // namespace apm::core
