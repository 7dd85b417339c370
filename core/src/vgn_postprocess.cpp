#include "apm/core/vgn_postprocess.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apm::core {
namespace {

constexpr int kR = kVgnResolution;

std::size_t at(int i, int j, int k) { return (static_cast<std::size_t>(i) * kR + j) * kR + k; }

// SciPy's gaussian_filter1d kernel: truncate 4 sigma, normalised.
std::vector<double> gaussianKernel(double sigma) {
  const int radius = static_cast<int>(4.0 * sigma + 0.5);
  std::vector<double> w(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0;
  for (int x = -radius; x <= radius; ++x) sum += w[static_cast<std::size_t>(x + radius)] = std::exp(-0.5 * x * x / (sigma * sigma));
  for (double& v : w) v /= sum;
  return w;
}

// One axis pass (axis 0 = i, 1 = j, 2 = k), edges clamped, float storage between passes as SciPy.
std::vector<float> smoothAxis(const std::vector<float>& in, const std::vector<double>& w, int axis) {
  const int radius = static_cast<int>(w.size() / 2);
  std::vector<float> out(in.size());
  for (int i = 0; i < kR; ++i)
    for (int j = 0; j < kR; ++j)
      for (int k = 0; k < kR; ++k) {
        double acc = 0;
        for (int d = -radius; d <= radius; ++d) {
          int p[3] = {i, j, k};
          p[axis] = std::clamp(p[axis] + d, 0, kR - 1);
          acc += w[static_cast<std::size_t>(d + radius)] * in[at(p[0], p[1], p[2])];
        }
        out[at(i, j, k)] = static_cast<float>(acc);
      }
  return out;
}

// Observed free space dilated `steps` times through the 6-neighbourhood, never into the inside.
std::vector<char> surfaceBand(const std::vector<float>& grid, int steps) {
  std::vector<char> band(grid.size()), inside(grid.size());
  for (std::size_t n = 0; n < grid.size(); ++n) {
    band[n] = grid[n] > 0.5f;
    inside[n] = grid[n] > 1e-3f && grid[n] < 0.5f;
  }
  static constexpr int kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int s = 0; s < steps; ++s) {
    std::vector<char> next = band;
    for (int i = 0; i < kR; ++i)
      for (int j = 0; j < kR; ++j)
        for (int k = 0; k < kR; ++k) {
          if (band[at(i, j, k)] || inside[at(i, j, k)]) continue;
          for (const auto& d : kSteps) {
            const int a = i + d[0], b = j + d[1], c = k + d[2];
            if (a >= 0 && b >= 0 && c >= 0 && a < kR && b < kR && c < kR && band[at(a, b, c)]) {
              next[at(i, j, k)] = 1;
              break;
            }
          }
        }
    band.swap(next);
  }
  return band;
}

// Maximum over the window offsets [-w/2, w - w/2 - 1] per axis, clipped (SciPy's maximum_filter;
// its reflecting edge adds no value outside the clipped window). Separable.
std::vector<float> maximumFilter(const std::vector<float>& in, int window) {
  const int lo = -(window / 2), hi = window - window / 2 - 1;
  std::vector<float> cur = in, next(in.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < kR; ++i)
      for (int j = 0; j < kR; ++j)
        for (int k = 0; k < kR; ++k) {
          int p[3] = {i, j, k};
          const int centre = p[axis];
          float m = cur[at(i, j, k)];
          for (int d = std::max(0, centre + lo); d <= std::min(kR - 1, centre + hi); ++d) {
            p[axis] = d;
            m = std::max(m, cur[at(p[0], p[1], p[2])]);
          }
          next[at(i, j, k)] = m;
        }
    cur.swap(next);
  }
  return cur;
}

void checkSizes(const std::vector<float>& a, const VgnOutput& o, const char* what) {
  if (a.size() != kVgnVoxelCount || o.quality.size() != kVgnVoxelCount ||
      o.rotation.size() != 4 * kVgnVoxelCount || o.width.size() != kVgnVoxelCount)
    throw std::invalid_argument(std::string(what) + ": volumes must be 40^3 (rotation 4 x 40^3)");
}

}  // namespace

std::string VgnPostprocessConfig::validate() const {
  std::string e;
  if (!(quality_sigma_voxels >= 0.0) || quality_sigma_voxels > 5.0) e += "quality_sigma_voxels must be in [0, 5]; ";
  if (surface_band_voxels < 0 || surface_band_voxels > kR) e += "surface_band_voxels must be in [0, 40]; ";
  if (!(min_width_voxels <= max_width_voxels)) e += "min_width_voxels must be <= max_width_voxels; ";
  if (!(quality_threshold > 0.0 && quality_threshold <= 1.0)) e += "quality_threshold must be in (0, 1]; ";
  if (nms_window_voxels < 1 || nms_window_voxels > kR) e += "nms_window_voxels must be in [1, 40]; ";
  return e;
}

std::vector<float> vgnProcessQuality(const std::vector<float>& grid, const VgnOutput& output,
                                     const VgnPostprocessConfig& config) {
  checkSizes(grid, output, "vgnProcessQuality");
  std::vector<float> q = output.quality;
  if (config.quality_sigma_voxels > 0.0) {
    const std::vector<double> w = gaussianKernel(config.quality_sigma_voxels);
    for (int axis = 0; axis < 3; ++axis) q = smoothAxis(q, w, axis);
  }
  const std::vector<char> band = surfaceBand(grid, config.surface_band_voxels);
  // Compared in float like NumPy does (a float32 array against a Python float).
  const auto min_width = static_cast<float>(config.min_width_voxels);
  const auto max_width = static_cast<float>(config.max_width_voxels);
  for (std::size_t n = 0; n < q.size(); ++n)
    if (!band[n] || output.width[n] < min_width || output.width[n] > max_width) q[n] = 0.0f;
  return q;
}

VgnVoxelGrasp vgnVoxelGraspAt(const VgnOutput& output, const Eigen::Vector3i& voxel,
                              float quality) {
  const std::size_t n = at(voxel.x(), voxel.y(), voxel.z());
  const auto r = [&](std::size_t c) { return output.rotation[c * kVgnVoxelCount + n]; };
  return {voxel, Eigen::Quaternionf(r(3), r(0), r(1), r(2)).normalized(), output.width[n], quality};
}

std::vector<VgnVoxelGrasp> vgnSelectGrasps(const std::vector<float>& quality, const VgnOutput& output,
                                           const VgnPostprocessConfig& config) {
  checkSizes(quality, output, "vgnSelectGrasps");
  std::vector<float> q = quality;
  const auto threshold = static_cast<float>(config.quality_threshold);
  for (float& v : q)
    if (v < threshold) v = 0.0f;
  const std::vector<float> max = maximumFilter(q, config.nms_window_voxels);
  std::vector<VgnVoxelGrasp> grasps;
  for (int i = 0; i < kR; ++i)
    for (int j = 0; j < kR; ++j)
      for (int k = 0; k < kR; ++k) {
        const std::size_t n = at(i, j, k);
        if (q[n] == 0.0f || q[n] != max[n]) continue;
        grasps.push_back(vgnVoxelGraspAt(output, {i, j, k}, q[n]));
      }
  return grasps;
}

std::vector<VgnVoxelGrasp> vgnDetectGrasps(const std::vector<float>& grid, const VgnOutput& output,
                                           const VgnPostprocessConfig& config) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnPostprocessConfig: " + e);
  return vgnSelectGrasps(vgnProcessQuality(grid, output, config), output, config);
}

Eigen::Isometry3d vgnGraspPose_G(const VgnVoxelGrasp& grasp, double voxel_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = grasp.rotation.cast<double>().toRotationMatrix();
  T.translation() = grasp.voxel.cast<double>() * voxel_m;
  return T;
}

}  // namespace apm::core
