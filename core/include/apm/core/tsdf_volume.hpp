#pragma once
// The target-region TSDF: a uniform cube of voxels around the target object, with the
// semantics of Open3D 0.16 `UniformTSDFVolume::Integrate` (NoColor), as the reference uses it.
//
// Grid: voxel (i, j, k) has its centre at origin_W + (i + 0.5, j + 0.5, k + 0.5) * voxel;
// storage index = (i * res + j) * res + k (x-major, "C order [x][y][z]", like Open3D's IndexOf
// and the NumPy export).
//
// Integration of one depth image (per voxel, exactly Open3D's recipe):
//   p_C = T_C_W * centre;  skip if p_C.z <= 0;
//   u_f = p_C.x * fx / p_C.z + cx + 0.5 (same for v); skip unless 0.0001 <= u_f < width - 0.0001;
//   (u, v) = (int(u_f), int(v_f)), i.e. the nearest pixel centre;  d = depth(u, v), skip if d <= 0;
//   sdf = (d - p_C.z) * sqrt(1 + ((u - cx) / fx)^2 + ((v - cy) / fy)^2)   (ray-length scaling);
//   if sdf > -truncation: tsdf = min(1, sdf / truncation); running average, weight += 1.
// Values are the normalised TSDF in (-1, 1]; positive in front of the surface (free space).
// An unobserved voxel has weight 0 (its stored tsdf is 0, like Open3D; `tsdfOrUnobserved`
// gives -1 there, the value the information-gain code and the NumPy export use).
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/camera.hpp"

namespace apm::core {

// TsdfVolume::Config (defined outside the class so it can be a default argument).
struct TsdfVolumeConfig {
  double size_m = 0.3;        // cube edge length (reference: 0.3 m)
  int resolution = 40;        // voxels per edge (reference: 40 -> 7.5 mm voxels)
  double truncation_m = 0.03; // sdf_trunc (reference: 4 voxels = 0.03 m)
  int num_threads = 1;        // integration threads (slabs of x); 1 = no threads spawned

  [[nodiscard]] double voxelSize_m() const { return size_m / resolution; }
  // Empty string when usable, otherwise what is wrong (field named).
  [[nodiscard]] std::string validate() const;
  bool operator==(const TsdfVolumeConfig&) const = default;
};

class TsdfVolume {
 public:
  using Config = TsdfVolumeConfig;

  // Throws std::invalid_argument if config.validate() fails.
  explicit TsdfVolume(const Config& config = Config{},
                      const Eigen::Vector3d& origin_W = Eigen::Vector3d::Zero());

  // The reference placement: x, y = target centre - size/2 (the cube is centred on the target
  // in x and y), z = target bottom + 0.01 m (the cube starts 1 cm above the table top).
  static constexpr double kOriginAboveBottom_m = 0.01;
  [[nodiscard]] static Eigen::Vector3d originForTarget(const Eigen::Vector3d& target_centre_W,
                                                       double target_bottom_z_m,
                                                       double size_m = 0.3);

  // Integrates one depth image (size must match the intrinsics, else std::invalid_argument).
  // T_W_C maps optical-frame points to world points.
  void integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                 const Eigen::Isometry3d& T_W_C);

  // Clears all voxels (weight 0, tsdf 0); keeps or moves the origin.
  void reset();
  void reset(const Eigen::Vector3d& origin_W);

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] int resolution() const { return config_.resolution; }
  [[nodiscard]] double voxelSize_m() const { return voxel_m_; }
  [[nodiscard]] double truncation_m() const { return config_.truncation_m; }
  [[nodiscard]] const Eigen::Vector3d& origin_W() const { return origin_W_; }
  [[nodiscard]] std::size_t voxelCount() const { return tsdf_.size(); }

  [[nodiscard]] bool inBounds(int i, int j, int k) const {
    const int r = config_.resolution;
    return i >= 0 && j >= 0 && k >= 0 && i < r && j < r && k < r;
  }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    const auto r = static_cast<std::size_t>(config_.resolution);
    return (static_cast<std::size_t>(i) * r + static_cast<std::size_t>(j)) * r +
           static_cast<std::size_t>(k);
  }
  // Unchecked accessors (use inBounds first).
  [[nodiscard]] float tsdf(int i, int j, int k) const { return tsdf_[index(i, j, k)]; }
  [[nodiscard]] float weight(int i, int j, int k) const { return weight_[index(i, j, k)]; }
  [[nodiscard]] bool observed(int i, int j, int k) const { return weight_[index(i, j, k)] > 0.0f; }
  // Normalised TSDF, -1 for unobserved voxels and for indices outside the grid.
  [[nodiscard]] float tsdfOrUnobserved(int i, int j, int k) const {
    if (!inBounds(i, j, k)) return -1.0f;
    const std::size_t n = index(i, j, k);
    return weight_[n] > 0.0f ? tsdf_[n] : -1.0f;
  }
  [[nodiscard]] std::size_t observedCount() const;

  // Raw storage, index() layout.
  [[nodiscard]] const std::vector<float>& tsdfData() const { return tsdf_; }
  [[nodiscard]] const std::vector<float>& weightData() const { return weight_; }
  // Replaces the contents (e.g. from a saved grid). Sizes must equal voxelCount(), values must be
  // finite, tsdf in [-1, 1] and weights >= 0; otherwise std::invalid_argument.
  void setData(std::vector<float> tsdf, std::vector<float> weight);

  // World <-> voxel.
  [[nodiscard]] Eigen::Vector3d voxelCentre_W(int i, int j, int k) const {
    return origin_W_ + voxel_m_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  // Continuous grid coordinates in which voxel centres are integers: (p - origin) / voxel - 0.5.
  [[nodiscard]] Eigen::Vector3d worldToGrid(const Eigen::Vector3d& p_W) const {
    return (p_W - origin_W_) / voxel_m_ - Eigen::Vector3d::Constant(0.5);
  }
  // The voxel containing p_W (floor); may be out of bounds.
  [[nodiscard]] Eigen::Vector3i worldToVoxel(const Eigen::Vector3d& p_W) const;
  [[nodiscard]] bool containsWorld(const Eigen::Vector3d& p_W) const;
  // Trilinear interpolation of tsdfOrUnobserved between voxel centres (-1 outside the grid).
  [[nodiscard]] double sampleTsdf(const Eigen::Vector3d& p_W) const;

 private:
  void updateMultiplier(const CameraIntrinsics& intrinsics);
  void integrateSlab(int i_begin, int i_end, const DepthImage& depth,
                     const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_C_W);

  Config config_;
  double voxel_m_;
  Eigen::Vector3d origin_W_;
  std::vector<float> tsdf_;
  std::vector<float> weight_;
  // Per-pixel depth -> ray length factor, cached for the last intrinsics seen.
  CameraIntrinsics multiplier_intrinsics_;
  std::vector<float> multiplier_;
};

}  // namespace apm::core
