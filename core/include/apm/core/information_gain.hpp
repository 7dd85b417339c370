#pragma once
// Rear-side information gain IG_rear of candidate camera views (paper section II-C), with the
// reference implementation's ray pattern (actpermoma.py, raycast_on_voxel_array_torch).
//
// The sampling rule (the bench's per-ray reference follows it literally, count for count):
//  1. Pixels. The 8 corners of the rough target box are projected with the pinhole model; the
//     pixel rectangle is [round(min u), round(max u)] x [round(min v), round(max v)] (round half
//     to even, like np.round), clipped to the image [0, width-1] x [0, height-1]. Rays go through
//     u = u_lo + a * step_u for a = 0, 1, ... while u <= u_hi (same for v; the reference's arange
//     stops before u_hi). A box straddling the image plane is first clipped to optical
//     z >= Config::kNearZ_m (its corners in front and its edges' crossings of that plane are
//     projected); a box entirely behind it gives IG 0.
//  2. Ray. d_C = pixelRay(u, v).normalized(), d_W = R_W_C * d_C (Eigen, as written), from the
//     camera centre o_W. Ray parameters (metres along the ray) t_n = t_min + n * t_step for
//     n = 0, 1, ... while t_n < t_max, with t_min = max(0, min corner z - ray_start_before_box_m),
//     t_max = max corner z + ray_end_after_box_m, t_step = march_step_voxels * voxel.
//  3. Sample. In offset grid units g_o = (o_W - origin_W) / voxel + kGridOffset, g_d = d_W / voxel,
//     the sample is g = g_o + t_n * g_d and it reads voxel floor(g) - kGridOffset (the voxel
//     containing the point, i.e. the one whose centre is nearest; the offset of 16 voxels keeps
//     samples near the grid positive, so truncation is their floor); its value s_n is
//     tsdfOrUnobserved (-1 when unobserved or outside), and also -1 where |tsdf| reaches observed_band_limit: the reference reads its grid through
//     VGN's get_grid (Open3D ExtractVoxelPointCloud keeps -0.98 <= tsdf < 0.98 only), so far free
//     space reads like unknown space and only the thin bands around observed surfaces remain.
//  4. Cut. Samples are "negative" when s < 0 (inside the band behind a surface, unobserved, or
//     outside the grid) and "positive" when s >= 0 (observed free space or exactly on it). The ray
//     keeps samples s_0 .. s_c, where c is the first index with sign(s_c) != sign(s_c+1) (the
//     reference's "up to and including the first crossing": its argmin picks the last sample
//     before the flip); without a flip it keeps all. Unobserved space therefore reads like the
//     inside of an object, as in the reference: a ray through unknown space reaches the band
//     behind an observed surface from the far side (that band is the rear side the view would
//     reveal) and is cut where it emerges into the positive band in front of that surface; a ray
//     from the seen side is cut as it reaches the positive band, so a view of a seen face gains 0.
//     (With observed_band_limit > 1 observed free space stays positive: rays entering it from
//     outside the grid or from unknown space are cut there.)
//     (Differences from the reference: a sample of exactly 0 is positive here, the reference's
//     sign() makes it 0 and truncates rays oddly; t_min is clamped at 0; see also rule 5.)
//  5. Count. A kept sample counts if -1 < s < 0 and the centre of its voxel lies inside the
//     target box widened by box_margin_m (inclusive; the reference compares integer voxel indices,
//     i.e. min corners, strictly). IG = number of distinct such voxels.
//
// Speed (same samples, fewer looked at): a class byte per voxel; per view, the boxes around the
// positive-or-countable voxels of each 5^3 block and around the countable ones are projected
// into the image ("splatted" onto the ray lattice): a ray under no countable box is not cast at
// all (the per-ray ranges cover only the rectangle of the countable boxes' images), and a cast
// ray looks only at its samples between the nearest interesting box and the farthest countable
// box over its pixel (before that every sample is negative and uncountable, after it none
// counts). Views for which a box reaches behind the camera fall back to slab tests
// against the grid and the countable voxels' bounding box. Exit at the cut; one reused bitset per
// thread. (Skipping empty space with a voxel distance field was measured slower: rays are short,
// and each jump waits for the load that decides it.)
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

// How the automatic pixel step (pixel_step_px = 0) is chosen; both aim at rays about one voxel
// apart at the far side of the box, step = fx * voxel / (D + box diagonal) (fy for v):
//  FixedRange: D = pixel_step_range_m for every view (reference compute_ray_steps, D = min_z_dist).
//    The reference scores only views on its view sphere of radius min_z_dist + half the box
//    height around the box centre, so there this is "one voxel at the view's own range".
//  PerView: D = this view's distance to the box centre minus half the box height (>= 0): the
//    reference's own rule at each view's range (on the reference's sphere D = min_z_dist, the same
//    step). Views along paths stand nearer than the sphere (goals at 0.75-1 m), where the fixed
//    rule spaces rays well below a voxel, sampling the same voxels many times over.
enum class PixelStepRule : std::uint8_t { FixedRange, PerView };

struct InformationGainConfig {
  static constexpr double kNearZ_m = 1e-6;  // near plane for projecting the target box (rule 1)
  static constexpr double kGridOffset = 16.0;  // voxels added to grid coordinates (rule 3)

  // Pixel step of the ray pattern. 0 = automatic (pixel_step_rule; the reference's rule by
  // default: about one voxel at the far range, step_u = fx * voxel / (pixel_step_range_m + box
  // diagonal), fy for v). > 0: this step in pixels for every view.
  double pixel_step_px = 0.0;
  double pixel_step_range_m = 1.9;  // reference: min_z_dist (view sphere radius minus half height)
  PixelStepRule pixel_step_rule = PixelStepRule::FixedRange;  // used when pixel_step_px = 0
  double ray_start_before_box_m = 0.3;  // t_min = nearest corner depth - this (reference)
  double ray_end_after_box_m = 0.2;     // t_max = farthest corner depth + this (reference)
  double march_step_voxels = 1.7320508075688772;  // sqrt(3) voxels along the ray (reference); <= 8
  // Counting box: the target box grown per side (reference: 4 cm in x and y, 10 cm in z).
  Eigen::Vector3d box_margin_m{0.04, 0.04, 0.10};
  // Observed values outside [-limit, limit) read as unobserved (-1), as in the reference's grid
  // (0.98, see rule 3); any value > 1 keeps every observed value.
  double observed_band_limit = 0.98;
  int num_threads = 1;  // views evaluated in parallel by gains(); 1 = no threads spawned

  // Empty string when usable, otherwise what is wrong (field named).
  [[nodiscard]] std::string validate() const;
  bool operator==(const InformationGainConfig&) const = default;
};

// Precomputes what does not depend on the view (voxel classes, countable region), then scores
// any number of views. Copies what it needs: the volume may change or go away afterwards.
// Const calls are thread-safe.
class RearSideInformationGain {
 public:
  using Config = InformationGainConfig;

  // target_box_W: the rough target box (world). Throws std::invalid_argument for a bad config or
  // an empty / non-finite box.
  RearSideInformationGain(const TsdfVolume& volume, const Aabb& target_box_W,
                          const Config& config = Config{});

  // IG_rear of one view (T_W_C: optical frame -> world). Throws std::invalid_argument for bad
  // intrinsics or a non-finite pose.
  [[nodiscard]] std::int64_t gain(const Eigen::Isometry3d& T_W_C,
                                  const CameraIntrinsics& intrinsics) const;
  // IG_rear of many views, in order; num_threads <= 0 uses config().num_threads.
  [[nodiscard]] std::vector<std::int64_t> gains(const std::vector<Eigen::Isometry3d>& T_W_C,
                                                const CameraIntrinsics& intrinsics,
                                                int num_threads = 0) const;

  // Voxels that some view could count (-1 < tsdf < 0, centre in the widened box).
  [[nodiscard]] std::int64_t countableVoxels() const { return countable_; }
  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const Aabb& countBox_W() const { return count_box_W_; }

 private:
  // Axis-aligned world box around a block's positive-or-countable (or countable) voxels.
  struct BlockBox {
    Eigen::Vector3d lo_W, hi_W;
  };
  // Per-thread buffers reused across views.
  struct Scratch {
    std::vector<std::uint64_t> visited;  // counted voxels, one bit each
    std::vector<double> col_u, ray_x;    // per column of rays: u and the pixel ray's x
    std::vector<double> row_v, ray_y;    // per row of rays: v and the pixel ray's y
    std::vector<double> t;               // per sample: t_n
    std::vector<double> t_first, t_last;  // per ray: range that can matter (block splats)
    struct RayJob {
      Eigen::Vector3d gd;         // grid-unit direction
      std::int64_t n_lo, n_hi;    // samples to march
      std::size_t a, b;           // lattice column and row
    };
    std::vector<RayJob> jobs;
    // Lattice index rectangle [a0, a1] x [b0, b1] (columns, rows); empty if a0 > a1 or b0 > b1.
    struct Rect {
      std::ptrdiff_t a0 = 0, a1 = -1, b0 = 0, b1 = -1;
      [[nodiscard]] bool empty() const { return a0 > a1 || b0 > b1; }
      [[nodiscard]] std::ptrdiff_t width() const { return a1 - a0 + 1; }
      [[nodiscard]] std::size_t cells() const {
        return empty() ? 0 : static_cast<std::size_t>(width() * (b1 - b0 + 1));
      }
      [[nodiscard]] Rect united(const Rect& o) const {
        if (empty()) return o;
        return {std::min(a0, o.a0), std::max(a1, o.a1), std::min(b0, o.b0), std::max(b1, o.b1)};
      }
    };
    struct BoxFootprint {
      Rect rect;  // non-empty
      const BlockBox* box;
    };
    std::vector<BoxFootprint> near_boxes, far_boxes;  // interesting / countable boxes' footprints
    Rect rect;  // the countable footprints' union: t_first and t_last cover it, row by row
  };
  static constexpr std::size_t kMaxSplatRays = std::size_t{1} << 20;  // larger lattices: slabs
  static constexpr double kSplatNearZ_m = 1e-3;  // boxes nearer the image plane: slabs
  // A view's ray lattice: columns u_lo + a step.x (a < n_cols), rows likewise.
  struct RayLattice {
    const Eigen::Isometry3d& T_C_W;
    const Eigen::Vector3d& o_W;  // camera centre, T_W_C's translation
    double u_lo, v_lo;
    Eigen::Vector2d step;
    std::size_t n_cols, n_rows;
  };
  // The lattice rectangle under box's image; false if the box is not wholly in front.
  bool footprint(const BlockBox& box, const RayLattice& lattice, const CameraIntrinsics& in,
                 Scratch::Rect& rect) const;
  // Per-ray sample ranges from the block boxes into scratch (gainWith); false: no splatting.
  bool splatRayRanges(const RayLattice& lattice, const CameraIntrinsics& in, Scratch& sc) const;
  std::int64_t gainWith(const Eigen::Isometry3d& T_W_C, const CameraIntrinsics& intrinsics,
                        Scratch& scratch) const;

  Config config_;
  Aabb target_box_W_;
  Aabb count_box_W_;
  int res_;
  double voxel_m_;
  Eigen::Vector3d origin_W_;
  std::vector<std::uint8_t> cls_;  // per voxel: kNegative | kCountable bits
  std::int64_t countable_ = 0;
  Eigen::Vector3i count_lo_{0, 0, 0}, count_hi_{-1, -1, -1};  // index bounds of countable voxels
  std::vector<BlockBox> interesting_boxes_;  // per block of voxels: its positive or countable ones
  std::vector<BlockBox> countable_boxes_;    // per block of voxels: its countable ones
};

// One-off conveniences (precompute + score).
[[nodiscard]] std::int64_t rearSideInformationGain(const TsdfVolume& volume, const Aabb& target_box_W,
                                                   const Eigen::Isometry3d& T_W_C,
                                                   const CameraIntrinsics& intrinsics,
                                                   const InformationGainConfig& config = {});
[[nodiscard]] std::vector<std::int64_t> rearSideInformationGains(
    const TsdfVolume& volume, const Aabb& target_box_W, const std::vector<Eigen::Isometry3d>& T_W_C,
    const CameraIntrinsics& intrinsics, const InformationGainConfig& config = {});

// The pixel steps (u, v) the config gives for this box (rule 1 above) for a view at camera
// position eye_W (only PixelStepRule::PerView reads it).
[[nodiscard]] Eigen::Vector2d informationGainPixelStep(const InformationGainConfig& config,
                                                       const CameraIntrinsics& intrinsics,
                                                       double voxel_m, const Aabb& target_box_W,
                                                       const Eigen::Vector3d& eye_W);
// The same for D = pixel_step_range_m: the step of every view under FixedRange.
[[nodiscard]] Eigen::Vector2d informationGainPixelStep(const InformationGainConfig& config,
                                                       const CameraIntrinsics& intrinsics,
                                                       double voxel_m, const Aabb& target_box_W);

}  // namespace apm::core
