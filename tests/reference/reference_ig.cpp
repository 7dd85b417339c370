#include "reference_ig.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace apm::reference {

std::int64_t referenceRearSideIg(const core::TsdfVolume& volume, const core::Aabb& target_box_W,
                                 const Eigen::Isometry3d& T_W_C,
                                 const core::CameraIntrinsics& in,
                                 const core::InformationGainConfig& config) {
  const double near_z = core::InformationGainConfig::kNearZ_m;
  const double offset = core::InformationGainConfig::kGridOffset;
  const double voxel = volume.voxelSize_m();
  const int res = volume.resolution();

  // Rule 1: the box's corners in the camera frame; project those in front of the near plane and
  // the points where the box's edges cross it.
  const Eigen::Isometry3d T_C_W = T_W_C.inverse();
  std::vector<Eigen::Vector3d> corners_C;
  for (int c = 0; c < 8; ++c)
    corners_C.push_back(T_C_W * Eigen::Vector3d(
                                    (c & 1) ? target_box_W.max_m.x() : target_box_W.min_m.x(),
                                    (c & 2) ? target_box_W.max_m.y() : target_box_W.min_m.y(),
                                    (c & 4) ? target_box_W.max_m.z() : target_box_W.min_m.z()));
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (const auto& p : corners_C) {
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  if (z_max < near_z) return 0;
  std::vector<Eigen::Vector3d> visible;
  for (const auto& p : corners_C)
    if (p.z() >= near_z) visible.push_back(p);
  for (int a = 0; a < 8; ++a)
    for (const int bit : {1, 2, 4}) {
      if (a & bit) continue;
      const Eigen::Vector3d& pa = corners_C[static_cast<std::size_t>(a)];
      const Eigen::Vector3d& pb = corners_C[static_cast<std::size_t>(a | bit)];
      if ((pa.z() < near_z) != (pb.z() < near_z))
        visible.push_back(pa + (near_z - pa.z()) / (pb.z() - pa.z()) * (pb - pa));
    }
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double v_min = u_min, v_max = -u_min;
  for (const auto& p : visible) {
    u_min = std::min(u_min, in.fx_px * p.x() / p.z() + in.cx_px);
    u_max = std::max(u_max, in.fx_px * p.x() / p.z() + in.cx_px);
    v_min = std::min(v_min, in.fy_px * p.y() / p.z() + in.cy_px);
    v_max = std::max(v_max, in.fy_px * p.y() / p.z() + in.cy_px);
  }
  const auto rnd = [](double x) { return std::nearbyint(std::clamp(x, -1e9, 1e9)); };
  const double u_lo = std::max(0.0, rnd(u_min));
  const double u_hi = std::min(static_cast<double>(in.width_px - 1), rnd(u_max));
  const double v_lo = std::max(0.0, rnd(v_min));
  const double v_hi = std::min(static_cast<double>(in.height_px - 1), rnd(v_max));

  double step_u = config.pixel_step_px, step_v = config.pixel_step_px;
  if (config.pixel_step_px <= 0.0) {
    const double range = config.pixel_step_range_m + target_box_W.size().norm();
    step_u = std::max(0.01, in.fx_px * voxel / range);
    step_v = std::max(0.01, in.fy_px * voxel / range);
  }

  // Rule 2: the ray parameters.
  const double t_min = std::max(0.0, z_min - config.ray_start_before_box_m);
  const double t_max = z_max + config.ray_end_after_box_m;
  const double t_step = config.march_step_voxels * voxel;

  const core::Aabb count_box = target_box_W.inflated(config.box_margin_m);
  const double limit = config.observed_band_limit;
  std::set<std::size_t> counted;
  for (std::int64_t a = 0;; ++a) {
    const double u = u_lo + static_cast<double>(a) * step_u;
    if (u > u_hi) break;
    for (std::int64_t b = 0;; ++b) {
      const double v = v_lo + static_cast<double>(b) * step_v;
      if (v > v_hi) break;
      const Eigen::Matrix3d R_W_C = T_W_C.linear();
      const Eigen::Vector3d d_W = R_W_C * in.pixelRay(u, v).normalized();
      const Eigen::Vector3d g_o =
          ((T_W_C.translation() - volume.origin_W()) / voxel).array() + offset;
      const Eigen::Vector3d g_d = d_W / voxel;
      bool prev_negative = false;
      for (std::int64_t n = 0;; ++n) {
        const double t = t_min + static_cast<double>(n) * t_step;
        if (!(t < t_max)) break;
        // Rule 3: the voxel containing the sample, its value as the reference's grid reads it.
        const Eigen::Vector3d g = g_o + t * g_d;
        float s = -1.0f;
        int i = -1, j = -1, k = -1;
        if (g.minCoeff() >= offset && g.maxCoeff() < offset + res) {
          i = static_cast<int>(std::floor(g.x()) - offset);
          j = static_cast<int>(std::floor(g.y()) - offset);
          k = static_cast<int>(std::floor(g.z()) - offset);
          s = volume.tsdfOrUnobserved(i, j, k);
          if (!(s >= -limit && s < limit)) s = -1.0f;
        }
        // Rule 4: stop at the first sample whose sign differs from the previous one.
        const bool negative = s < 0.0f;
        if (n > 0 && negative != prev_negative) break;
        prev_negative = negative;
        // Rule 5.
        if (s > -1.0f && s < 0.0f && count_box.contains(volume.voxelCentre_W(i, j, k)))
          counted.insert(volume.index(i, j, k));
      }
    }
  }
  return static_cast<std::int64_t>(counted.size());
}

}  // namespace apm::reference
