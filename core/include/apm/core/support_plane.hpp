#pragma once
// The table top under the target, estimated from the depth images alone: a horizontal support
// plane (height) and its observed extent in x-y.
//
// Each image's points (every pixel_stride-th pixel) whose height lies in a search band around
// the rough target box's bottom (the box's bottom is the objects' resting height, the reference
// gives it) are binned by height (height_bin_m) and into a coarse x-y grid (cell_m). The plane
// is the mean height of the points in the fullest height bin (a table top seen from above puts
// far more points into one bin than any object's side); its extent is the bounding rectangle of
// the grid cells holding at least min_cell_points points within plane_tolerance_m of that height
// and 8-connected to the cell under the target, so a shelf or floor obstacle at the same height
// elsewhere is not taken for the table.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"

namespace apm::core {

struct SupportPlaneConfig {
  double search_below_m = 0.10;    // band starts this far below the target box's bottom
  double search_above_m = 0.03;    // and ends this far above it
  double height_bin_m = 0.005;     // height histogram bin
  double plane_tolerance_m = 0.01; // a point this close to the plane height supports a cell
  double cell_m = 0.04;            // x-y grid of the extent
  double grid_half_size_m = 1.5;   // the grid spans this far around the target in x and y
  int min_cell_points = 2;         // points a cell needs to count as table
  int min_plane_points = 50;       // fewer points in the fullest bin: no estimate yet
  int pixel_stride = 2;            // every n-th pixel in u and v

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const SupportPlaneConfig&) const = default;
};

struct SupportPlane {
  double height_m = 0.0;                       // world z of the top surface
  Eigen::Vector2d min_xy_m = Eigen::Vector2d::Zero();  // observed extent (cell bounds)
  Eigen::Vector2d max_xy_m = Eigen::Vector2d::Zero();
  int points = 0;                              // points in the plane's height bin
};

class SupportPlaneEstimator {
 public:
  using Config = SupportPlaneConfig;

  // Throws std::invalid_argument for a bad config.
  SupportPlaneEstimator(const Aabb& rough_target_W, const Config& config = Config{});

  void integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                 const Eigen::Isometry3d& T_W_C);
  void reset();
  // The current estimate; empty until min_plane_points points agree on a height.
  [[nodiscard]] std::optional<SupportPlane> estimate() const;

 private:
  [[nodiscard]] int cellIndex(const Eigen::Vector2d& p_W) const;  // -1 outside the grid
  [[nodiscard]] std::vector<std::uint8_t> connectedTableCells(int best_bin) const;

  Config config_;
  Eigen::Vector2d target_xy_;
  double band_lo_m_ = 0.0;
  int bins_ = 0;
  int cells_ = 0;  // per side
  std::vector<int> bin_count_;
  std::vector<double> bin_sum_m_;
  // Per cell and height bin, the points seen (cells_ * cells_ * bins_).
  std::vector<std::uint16_t> cell_bin_count_;
};

}  // namespace apm::core
