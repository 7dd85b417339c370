#pragma once
// What the robot learns about obstacles from its depth images (never from simulator truth):
// a 3D log-odds voxel grid over the floor area, projected to a 2D OccupancyGrid.
//
// Update (integrate): for every pixel_stride-th pixel in u and v with a reading d > 0, the point
// p = T_W_C * (d * pixelRay(u, v)) and the ray from the camera centre to p are traced through
// the voxel grid (Amanatides-Woo DDA, clipped to the grid box):
//  - a reading whose ray length exceeds max_range_m is cut at max_range_m and only clears
//    (the true surface lies beyond, so the first max_range_m are free);
//  - otherwise every voxel before the end voxel gets a miss, and the end voxel a hit, unless p is
//    a floor point (p.z < floor_max_z_m): then the end voxel gets nothing and the 2D cell under p
//    records "floor seen";
//  - d == 0 (no return, or a sensor dropout) is ignored: it clears nothing (the renderer's "0"
//    also means "nothing within far", but noise dropouts read 0 too, so clearing would be unsafe).
// Per image, each voxel is updated at most once and hits win over misses (as OctoMap does), so
// rays that graze an obstacle's voxel on their way to a farther surface do not erase it.
// Surface fill (surface_fill_max_gap_m): the end points of neighbouring sampled pixels that lie
// on one surface (closer than the gap, neither a floor point) are joined and the voxels between
// them count as hits too: at grazing angles the end points are sparser than the cells (a table
// top seen at 10 deg from 2 m: about 0.12 m apart at stride 2), and without the fill the cells
// between them would see only misses from rays skimming the top.
//
// Projection (grid): Occupied if some voxel whose centre lies in [min_obstacle_z_m,
// max_obstacle_z_m] has log-odds > occupied_log_odds; else Free if the floor was seen in the cell
// or every such voxel of the column is observed free (log-odds < free_log_odds); else Unknown.
// A ray into the floor under a table traverses only voxels below the table top, so the table
// top's voxels (seen from above) keep their hits and the cell stays Occupied.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/camera.hpp"
#include "apm/core/occupancy_grid.hpp"

namespace apm::core {

// NavigationMap::Config (defined outside the class so it can be a default argument).
struct NavigationMapConfig {
  double size_m = 8.0;    // square side (reference occupancy grid: 8 m x 8 m)
  double cell_m = 0.08;   // 2D cell and voxel x/y size (100 x 100 cells)
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  double min_z_m = 0.0;   // vertical extent of the voxel grid
  double max_z_m = 2.0;
  double voxel_z_m = 0.08;
  double floor_max_z_m = 0.05;     // end points below this are floor
  double min_obstacle_z_m = 0.08;  // obstacle band (voxel centres), up to about robot height
  double max_obstacle_z_m = 1.5;
  double max_range_m = 4.5;        // ray length cap
  int pixel_stride = 2;            // every n-th pixel in u and v
  // Surface fill: the voxels between the end points of neighbouring sampled pixels closer than
  // this are hits too (0 = off); closes holes on surfaces seen at grazing angles.
  double surface_fill_max_gap_m = 0.25;
  float log_odds_hit = 0.85f;
  float log_odds_miss = -0.4f;
  float log_odds_min = -2.0f;
  float log_odds_max = 3.5f;
  float occupied_log_odds = 0.0f;  // > this: occupied
  float free_log_odds = 0.0f;      // < this: observed free

  [[nodiscard]] int cellsXY() const;  // round(size_m / cell_m)
  [[nodiscard]] int cellsZ() const;   // round((max_z_m - min_z_m) / voxel_z_m)
  [[nodiscard]] std::string validate() const;
  bool operator==(const NavigationMapConfig&) const = default;
};

class NavigationMap {
 public:
  using Config = NavigationMapConfig;

  // Throws std::invalid_argument if config.validate() fails.
  explicit NavigationMap(const Config& config = Config{});

  void integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                 const Eigen::Isometry3d& T_W_C);
  // The same with the rays split over num_threads threads (<= 1: none spawned); the map is the
  // same for any thread count.
  void integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                 const Eigen::Isometry3d& T_W_C, int num_threads);
  // Declares a disk known free (e.g. the robot's own footprint at start): its obstacle-band
  // voxels are set to log_odds_min and the floor is marked seen. Later hits can still override.
  void markFree(const Eigen::Vector2d& centre_W, double radius_m);
  void reset();

  // The 2D projection (computed on demand).
  [[nodiscard]] OccupancyGrid grid() const;

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] int nx() const { return nxy_; }
  [[nodiscard]] int ny() const { return nxy_; }
  [[nodiscard]] int nz() const { return nz_; }
  [[nodiscard]] Eigen::Vector3d gridOrigin_W() const;  // min corner of the voxel grid
  [[nodiscard]] float logOdds(int ix, int iy, int iz) const { return log_odds_[index(ix, iy, iz)]; }
  [[nodiscard]] bool floorSeen(int ix, int iy) const {
    return floor_seen_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nxy_) +
                       static_cast<std::size_t>(ix)] != 0;
  }
  [[nodiscard]] std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iy) * static_cast<std::size_t>(nxy_) +
            static_cast<std::size_t>(ix)) * static_cast<std::size_t>(nz_) +
           static_cast<std::size_t>(iz);
  }

 private:
  // Per-image marks (kMiss | kHit; hit wins) over the voxel grid padded by one voxel on every
  // side; the padding voxels carry kPad, so a walk needs no bounds checks: it ends when it
  // steps onto a padding voxel.
  static constexpr std::uint8_t kMiss = 1, kHit = 2, kPad = 0x80;
  // Amanatides-Woo walk of the segment g0 -> g1 (grid coordinates: voxel (ix, iy, iz) covers
  // [ix, ix + 1) x [iy, iy + 1) x [iz, iz + 1)) clipped to the grid box: every voxel before the
  // end voxel gets pass_mark, the end voxel (if the segment ends inside the grid) end_mark.
  void walk(const Eigen::Vector3d& g0, const Eigen::Vector3d& g1, std::uint8_t pass_mark,
            std::uint8_t end_mark, std::uint8_t* marks) const;  // marks: a padded mark grid
  [[nodiscard]] Eigen::Vector3d toGrid(const Eigen::Vector3d& p_W) const {
    return (p_W - origin_W_).cwiseQuotient(scale_);
  }
  // Applies the marks of grid rows [iy_begin, iy_end) to the log-odds and clears them, after
  // OR-ing in (and clearing) those of n_extra more mark grids (other integration threads').
  void applyMarks(int iy_begin, int iy_end, std::uint8_t* const* extra, int n_extra);

  Config config_;
  int nxy_;
  int nz_;
  Eigen::Vector3d origin_W_;
  Eigen::Vector3d scale_;               // voxel size (cell_m, cell_m, voxel_z_m)
  std::vector<float> log_odds_;         // column-major in z: index()
  std::vector<std::uint8_t> floor_seen_;
  std::vector<std::uint8_t> mark_;      // padded grid, (nxy + 2)^2 columns of nz + 2
  std::ptrdiff_t mark_stride_x_ = 0;    // padded strides (z: 1)
  std::ptrdiff_t mark_stride_y_ = 0;
  std::vector<std::vector<std::uint8_t>> extra_marks_;  // per extra integration thread: marks
  std::vector<std::vector<std::uint8_t>> extra_floor_;  // and floor cells seen
  std::vector<Eigen::Vector3f> ends_;
  std::vector<double> ray_x_, ray_y_;  // pixel ray components per sampled column / row
};

}  // namespace apm::core
