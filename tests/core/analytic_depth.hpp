#pragma once
// Test helper: exact depth images of analytic scenes (spheres, boxes, the floor z = 0), one ray
// through each pixel centre, so TSDF and map tests know the true surface.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/look_at.hpp"

namespace apm::test {

struct Sphere {
  Eigen::Vector3d centre;
  double radius;
};

struct AnalyticScene {
  std::vector<Sphere> spheres;
  std::vector<core::Aabb> boxes;
  bool floor = false;     // plane z = 0, seen from above
  double far_m = 100.0;   // depth beyond this reads 0

  // Ray parameter t > 0 of the first hit along o + t * d (infinity if none).
  [[nodiscard]] double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : spheres) {
      const Eigen::Vector3d oc = o - s.centre;
      const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - s.radius * s.radius;
      const double disc = b * b - a * c;
      if (disc < 0.0) continue;
      const double sq = std::sqrt(disc);
      double t = (-b - sq) / a;
      if (t <= 1e-9) t = (-b + sq) / a;
      if (t > 1e-9) best = std::min(best, t);
    }
    for (const auto& box : boxes) {
      double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
      bool ok = true;
      for (int a = 0; a < 3 && ok; ++a) {
        if (d[a] == 0.0) {
          ok = o[a] >= box.min_m[a] && o[a] <= box.max_m[a];
          continue;
        }
        double ta = (box.min_m[a] - o[a]) / d[a], tb = (box.max_m[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        ok = t0 <= t1;
      }
      if (ok && t0 > 1e-9) best = std::min(best, t0);
    }
    if (floor && d.z() < 0.0 && o.z() > 0.0) best = std::min(best, -o.z() / d.z());
    return best;
  }

  [[nodiscard]] core::DepthImage render(const core::CameraIntrinsics& in,
                                        const Eigen::Isometry3d& T_W_C) const {
    core::DepthImage img(in.width_px, in.height_px);
    const Eigen::Vector3d o = T_W_C.translation();
    for (int v = 0; v < in.height_px; ++v) {
      for (int u = 0; u < in.width_px; ++u) {
        const Eigen::Vector3d d = T_W_C.linear() * in.pixelRay(u, v);  // optical z = 1
        const double t = hit(o, d);  // = depth, since the optical-frame ray has z = 1
        img.at(u, v) = (std::isfinite(t) && t <= far_m) ? static_cast<float>(t) : 0.0f;
      }
    }
    return img;
  }
};

// Optical frame at eye looking at target, image x axis level (world z up).
inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  return core::lookAtCameraPose(eye, target);
}

inline core::CameraIntrinsics intrinsics320() { return {}; }
inline core::CameraIntrinsics intrinsics640() {
  core::CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx_px = in.fy_px = 461.0;
  in.cx_px = 320.0;
  in.cy_px = 240.0;
  return in;
}

// Euclidean signed distance to a box (negative inside).
inline double boxSignedDistance(const core::Aabb& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = b.center(), h = 0.5 * b.size();
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace apm::test
