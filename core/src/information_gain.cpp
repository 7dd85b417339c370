#include "apm/core/information_gain.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <utility>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace apm::core {
namespace {

constexpr std::uint8_t kNegative = 1;   // tsdf < 0, unobserved, or outside the grid
constexpr std::uint8_t kCountable = 2;  // -1 < tsdf < 0 and centre inside the counting box
constexpr int kBlock = 5;               // voxels per block edge (ray ranges, see gainWith)

// Corner pairs (indices: bit 0 = x max, bit 1 = y max, bit 2 = z max) joined by a box edge.
constexpr std::array<std::pair<std::size_t, std::size_t>, 12> kBoxEdges{{
    {0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};


// Parameter interval [t0, t1] where g_o + t g_d lies in [lo, hi) per axis; false if none.
// inv = 1 / g_d per axis (only used where g_d != 0). The interval only selects which samples to
// test, with a sample of slack, so multiplying by the inverse (not dividing) is fine.
inline bool clipSlab(const Eigen::Vector3d& go, const Eigen::Vector3d& gd, const Eigen::Vector3d& inv,
                     const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double& t0, double& t1) {
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (gd[a] == 0.0) {
      if (go[a] < lo[a] || go[a] >= hi[a]) return false;
      continue;
    }
    const double ta = (lo[a] - go[a]) * inv[a];
    const double tb = (hi[a] - go[a]) * inv[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 <= t1;
}

// floor(x) as an integer for sample indices; x is clamped first (it may be +-inf).
inline std::int64_t floorIndex(double x) {
  x = std::clamp(x, -2.0, 4e9);
  const auto i = static_cast<std::int64_t>(x);
  return i - (x < static_cast<double>(i) ? 1 : 0);
}

// Rules 3-5 on samples n_lo .. n_hi of one ray (g = go + t_n gd, grid units offset by ioff);
// every sample before n_lo must be negative and uncountable. Returns the newly counted voxels
// (marked in visited).
inline std::int64_t marchRay(const std::uint8_t* cls, unsigned r, const double* tn,
                             const Eigen::Vector3d& go, const Eigen::Vector3d& gd, int ioff,
                             std::int64_t n_lo, std::int64_t n_hi, std::uint64_t* visited) {
  const double gox = go.x(), goy = go.y(), goz = go.z();
  const double gdx = gd.x(), gdy = gd.y(), gdz = gd.z();
  // The class of sample n (kNegative outside the grid) and its voxel index.
  const auto sample = [&](std::int64_t n, unsigned& idx) -> unsigned {
    const double t = tn[n];
    const auto i = static_cast<unsigned>(static_cast<int>(gox + t * gdx) - ioff);
    const auto j = static_cast<unsigned>(static_cast<int>(goy + t * gdy) - ioff);
    const auto k = static_cast<unsigned>(static_cast<int>(goz + t * gdz) - ioff);
    const bool inside = (i < r) & (j < r) & (k < r);
    idx = inside ? (i * r + j) * r + k : 0u;
    const unsigned c = cls[idx];
    return inside ? c : unsigned{kNegative};
  };
  std::int64_t count = 0;
  const auto take = [&](unsigned idx) {
    std::uint64_t& word = visited[idx >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (idx & 63);
    count += (word & bit) == 0 ? 1 : 0;
    word |= bit;
  };
  // The sign of the run the ray is in: samples before n_lo are negative; sample 0 starts it.
  unsigned run = kNegative;
  std::int64_t n = n_lo;
  if (n == 0 && n <= n_hi) {
    unsigned idx = 0;
    const unsigned c = sample(0, idx);
    run = c & kNegative;
    if (c & kCountable) take(idx);
    ++n;
  }
  for (; n <= n_hi; ++n) {
    unsigned idx = 0;
    const unsigned c = sample(n, idx);
    if ((c & kNegative) != run) break;  // first sign flip: this sample is past the cut
    if (c & kCountable) take(idx);
  }
  return count;
}

std::string validateIntrinsics(const CameraIntrinsics& in) {
  const std::string err = in.validate();
  return err.empty() ? err : "intrinsics: " + err;
}

}  // namespace

std::string InformationGainConfig::validate() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(pixel_step_px) || (pixel_step_px != 0.0 && pixel_step_px < 0.01))
    return "pixel_step_px must be 0 (automatic) or >= 0.01";
  if (!finite(pixel_step_range_m) || pixel_step_range_m <= 0.0)
    return "pixel_step_range_m must be > 0";
  if (pixel_step_rule != PixelStepRule::FixedRange && pixel_step_rule != PixelStepRule::PerView)
    return "pixel_step_rule must be FixedRange or PerView";
  if (!finite(ray_start_before_box_m)) return "ray_start_before_box_m must be finite";
  if (!finite(ray_end_after_box_m)) return "ray_end_after_box_m must be finite";
  if (!finite(march_step_voxels) || march_step_voxels < 0.01 || march_step_voxels > 8.0)
    return "march_step_voxels must be in [0.01, 8]";
  if (!box_margin_m.allFinite() || (box_margin_m.array() < 0.0).any())
    return "box_margin_m must be finite and >= 0";
  if (!finite(observed_band_limit) || observed_band_limit <= 0.0)
    return "observed_band_limit must be > 0";
  if (num_threads < 1 || num_threads > 256) return "num_threads must be in [1, 256]";
  return {};
}

namespace {

Eigen::Vector2d pixelStepAt(const InformationGainConfig& config, const CameraIntrinsics& intrinsics,
                            double voxel_m, const Aabb& target_box_W, double d_m) {
  if (config.pixel_step_px > 0.0) return {config.pixel_step_px, config.pixel_step_px};
  // Reference (compute_ray_steps): about one voxel apart at the far side of the box.
  const double range_m = d_m + target_box_W.size().norm();
  // Floor of 0.01 px keeps the ray count bounded for extreme intrinsics.
  return {std::max(0.01, intrinsics.fx_px * voxel_m / range_m),
          std::max(0.01, intrinsics.fy_px * voxel_m / range_m)};
}

}  // namespace

Eigen::Vector2d informationGainPixelStep(const InformationGainConfig& config,
                                         const CameraIntrinsics& intrinsics, double voxel_m,
                                         const Aabb& target_box_W, const Eigen::Vector3d& eye_W) {
  double d_m = config.pixel_step_range_m;
  if (config.pixel_step_rule == PixelStepRule::PerView) {
    // The view's min_z_dist (reference: sphere radius = min_z_dist + half the box height). At
    // least one voxel, so that range > 0 even for a degenerate box.
    d_m = std::max((eye_W - target_box_W.center()).norm() - 0.5 * target_box_W.size().z(),
                   voxel_m);
  }
  return pixelStepAt(config, intrinsics, voxel_m, target_box_W, d_m);
}

Eigen::Vector2d informationGainPixelStep(const InformationGainConfig& config,
                                         const CameraIntrinsics& intrinsics, double voxel_m,
                                         const Aabb& target_box_W) {
  return pixelStepAt(config, intrinsics, voxel_m, target_box_W, config.pixel_step_range_m);
}

RearSideInformationGain::RearSideInformationGain(const TsdfVolume& volume, const Aabb& target_box_W,
                                                 const Config& config)
    : config_(config),
      target_box_W_(target_box_W),
      res_(volume.resolution()),
      voxel_m_(volume.voxelSize_m()),
      origin_W_(volume.origin_W()) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("InformationGainConfig." + err);
  if (!target_box_W.min_m.allFinite() || !target_box_W.max_m.allFinite() ||
      (target_box_W.min_m.array() > target_box_W.max_m.array()).any())
    throw std::invalid_argument("information gain: target box must be finite with min <= max");
  count_box_W_ = target_box_W.inflated(config.box_margin_m);

  const double limit = config.observed_band_limit;
  // Per-axis "voxel centre inside the counting box" (Aabb::contains on voxelCentre_W, axis by
  // axis: the same arithmetic).
  std::array<std::vector<char>, 3> inside;
  for (int a = 0; a < 3; ++a) {
    inside[static_cast<std::size_t>(a)].resize(static_cast<std::size_t>(res_));
    for (int i = 0; i < res_; ++i) {
      const double c = origin_W_[a] + voxel_m_ * (i + 0.5);
      inside[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)] =
          c >= count_box_W_.min_m[a] && c <= count_box_W_.max_m[a];
    }
  }
  const std::vector<float>& tsdf = volume.tsdfData();
  const std::vector<float>& weight = volume.weightData();
  cls_.assign(volume.voxelCount(), 0);
  count_lo_ = Eigen::Vector3i::Constant(res_);
  count_hi_ = Eigen::Vector3i::Constant(-1);
  // Blocks of kBlock^3 voxels: per block, the index box of its interesting voxels (positive,
  // where a ray can be cut, or countable) and of its countable ones (gainWith splats them into
  // the image to bound each ray's samples).
  const int nb = (res_ + kBlock - 1) / kBlock;
  struct IndexBox {
    Eigen::Vector3i lo, hi;
  };
  const IndexBox empty{Eigen::Vector3i::Constant(res_), Eigen::Vector3i::Constant(-1)};
  std::vector<IndexBox> block_interesting(static_cast<std::size_t>(nb * nb * nb), empty);
  std::vector<IndexBox> block_countable(block_interesting.size(), empty);
  const auto extend = [](IndexBox& box, const Eigen::Vector3i& ijk) {
    box.lo = box.lo.cwiseMin(ijk);
    box.hi = box.hi.cwiseMax(ijk);
  };
  for (int i = 0; i < res_; ++i)
    for (int j = 0; j < res_; ++j)
      for (int k = 0; k < res_; ++k) {
        const std::size_t n = volume.index(i, j, k);
        float s = weight[n] > 0.0f ? tsdf[n] : -1.0f;  // tsdfOrUnobserved
        if (!(s >= -limit && s < limit)) s = -1.0f;     // the reference's grid (rule 3)
        std::uint8_t c = s < 0.0f ? kNegative : 0;
        if (s > -1.0f && s < 0.0f && inside[0][static_cast<std::size_t>(i)] &&
            inside[1][static_cast<std::size_t>(j)] && inside[2][static_cast<std::size_t>(k)]) {
          c |= kCountable;
          ++countable_;
        }
        cls_[n] = c;
        if (c == kNegative) continue;  // neither positive nor countable
        const Eigen::Vector3i ijk(i, j, k);
        const auto b = static_cast<std::size_t>(((i / kBlock) * nb + j / kBlock) * nb + k / kBlock);
        extend(block_interesting[b], ijk);
        if (c & kCountable) {
          extend(block_countable[b], ijk);
          count_lo_ = count_lo_.cwiseMin(ijk);
          count_hi_ = count_hi_.cwiseMax(ijk);
        }
      }
  if (countable_ == 0) return;
  // As world boxes grown by 1e-6 voxel.
  const double grow = 1e-6 * voxel_m_;
  const auto worldBoxes = [&](const std::vector<IndexBox>& boxes, std::vector<BlockBox>& out) {
    for (const IndexBox& box : boxes) {
      if (box.hi.x() < 0) continue;
      out.push_back(BlockBox{
          (origin_W_ + voxel_m_ * box.lo.cast<double>()).array() - grow,
          (origin_W_ + voxel_m_ * (box.hi + Eigen::Vector3i::Ones()).cast<double>()).array() + grow});
    }
  };
  worldBoxes(block_interesting, interesting_boxes_);
  worldBoxes(block_countable, countable_boxes_);
}

std::int64_t RearSideInformationGain::gain(const Eigen::Isometry3d& T_W_C,
                                           const CameraIntrinsics& intrinsics) const {
  return gains({T_W_C}, intrinsics, 1).front();
}

std::vector<std::int64_t> RearSideInformationGain::gains(const std::vector<Eigen::Isometry3d>& T_W_C,
                                                         const CameraIntrinsics& intrinsics,
                                                         int num_threads) const {
  // Validate everything first: worker threads must not throw.
  if (const std::string err = validateIntrinsics(intrinsics); !err.empty())
    throw std::invalid_argument("information gain: " + err);
  for (std::size_t n = 0; n < T_W_C.size(); ++n)
    if (!T_W_C[n].matrix().allFinite())
      throw std::invalid_argument("information gain: view " + std::to_string(n) +
                                  " has a non-finite pose");
  std::vector<std::int64_t> out(T_W_C.size(), 0);
  if (countable_ == 0 || T_W_C.empty()) return out;  // nothing any view could reveal

  const std::size_t words = (cls_.size() + 63) / 64;
  const int wanted = num_threads > 0 ? num_threads : config_.num_threads;
  const auto threads = static_cast<std::size_t>(
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(wanted, 1)), 1, T_W_C.size()));
  if (threads == 1) {
    Scratch scratch;
    scratch.visited.resize(words);
    for (std::size_t n = 0; n < T_W_C.size(); ++n) out[n] = gainWith(T_W_C[n], intrinsics, scratch);
    return out;
  }
  // Views handed out one at a time (their costs differ several-fold with distance); each view's
  // count is independent, so results never depend on the thread count or the schedule.
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    Scratch scratch;
    scratch.visited.resize(words);
    for (std::size_t n = next.fetch_add(1, std::memory_order_relaxed); n < T_W_C.size();
         n = next.fetch_add(1, std::memory_order_relaxed))
      out[n] = gainWith(T_W_C[n], intrinsics, scratch);
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  return out;
}

bool RearSideInformationGain::footprint(const BlockBox& box, const RayLattice& lattice,
                                        const CameraIntrinsics& in, Scratch::Rect& rect) const {
  const Eigen::Isometry3d& T_C_W = lattice.T_C_W;
  const Eigen::Matrix3d R_C_W = T_C_W.linear();
  const Eigen::Vector3d p0 = T_C_W * box.lo_W;
  const Eigen::Vector3d e = box.hi_W - box.lo_W;
  const Eigen::Vector3d ex = R_C_W.col(0) * e.x(), ey = R_C_W.col(1) * e.y(), ez = R_C_W.col(2) * e.z();
  // The 8 corners (bit 0: +ex, bit 1: +ey, bit 2: +ez) per coordinate, plain arrays.
  std::array<double, 8> px{}, py{}, pz{};
  const auto corners = [](std::array<double, 8>& q, double q0, double dx, double dy, double dz) {
    q[0] = q0;
    q[1] = q0 + dx;
    q[2] = q0 + dy;
    q[3] = q[1] + dy;
    for (std::size_t c = 0; c < 4; ++c) q[c + 4] = q[c] + dz;
  };
  corners(px, p0.x(), ex.x(), ey.x(), ez.x());
  corners(py, p0.y(), ex.y(), ey.y(), ez.y());
  corners(pz, p0.z(), ex.z(), ey.z(), ez.z());
  double zmin = pz[0];
  for (std::size_t c = 1; c < 8; ++c) zmin = std::min(zmin, pz[c]);
  if (!(zmin >= kSplatNearZ_m)) return false;
  std::array<double, 8> wu{}, wv{};
  for (std::size_t c = 0; c < 8; ++c) {
    const double iz = 1.0 / pz[c];
    wu[c] = px[c] * iz;
    wv[c] = py[c] * iz;
  }
  double wu0 = wu[0], wu1 = wu[0], wv0 = wv[0], wv1 = wv[0];
  for (std::size_t c = 1; c < 8; ++c) {
    wu0 = std::min(wu0, wu[c]);
    wu1 = std::max(wu1, wu[c]);
    wv0 = std::min(wv0, wv[c]);
    wv1 = std::max(wv1, wv[c]);
  }
  // fx, fy > 0 (validated), so the extremes of u = fx x / z + cx are at those of x / z.
  const double umin = in.fx_px * wu0 + in.cx_px, umax = in.fx_px * wu1 + in.cx_px;
  const double vmin = in.fy_px * wv0 + in.cy_px, vmax = in.fy_px * wv1 + in.cy_px;
  // Lattice index ranges (1e-6 of a step wider), clamped before conversion.
  const auto span = [](double x0, double x1, double origin, double inv_s, std::size_t n,
                       std::ptrdiff_t& lo, std::ptrdiff_t& hi) {
    const double top = static_cast<double>(n) - 1.0;
    lo = static_cast<std::ptrdiff_t>(std::clamp(std::ceil((x0 - origin) * inv_s - 1e-6), 0.0, top + 1.0));
    hi = static_cast<std::ptrdiff_t>(std::clamp(std::floor((x1 - origin) * inv_s + 1e-6), -1.0, top));
  };
  span(umin, umax, lattice.u_lo, 1.0 / lattice.step.x(), lattice.n_cols, rect.a0, rect.a1);
  span(vmin, vmax, lattice.v_lo, 1.0 / lattice.step.y(), lattice.n_rows, rect.b0, rect.b1);
  return true;
}

bool RearSideInformationGain::splatRayRanges(const RayLattice& lattice, const CameraIntrinsics& in,
                                             Scratch& sc) const {
  const Eigen::Vector3d& o_W = lattice.o_W;
  // Every box's footprint first: one box not wholly in front means no splatting at all.
  const auto footprints = [&](const std::vector<BlockBox>& boxes,
                              std::vector<Scratch::BoxFootprint>& out) {
    out.clear();
    for (const BlockBox& box : boxes) {
      Scratch::Rect rect;
      if (!footprint(box, lattice, in, rect)) return false;
      if (!rect.empty()) out.push_back({rect, &box});
    }
    return true;
  };
  if (!footprints(interesting_boxes_, sc.near_boxes) || !footprints(countable_boxes_, sc.far_boxes))
    return false;
  // Only rays under a countable box are cast: the ranges cover those boxes' rectangle.
  Scratch::Rect& r = sc.rect;
  r = Scratch::Rect{};
  for (const Scratch::BoxFootprint& f : sc.far_boxes) r = r.united(f.rect);
  const double inf = std::numeric_limits<double>::infinity();
  sc.t_first.assign(r.cells(), inf);
  sc.t_last.assign(r.cells(), -inf);
  // The rectangle of f clipped to r, each cell updated by `update`.
  const auto fill = [&](const Scratch::Rect& f, std::vector<double>& t, auto update) {
    const std::ptrdiff_t a0 = std::max(f.a0, r.a0), a1 = std::min(f.a1, r.a1);
    for (std::ptrdiff_t b = std::max(f.b0, r.b0); b <= std::min(f.b1, r.b1); ++b) {
      double* row = t.data() + static_cast<std::size_t>((b - r.b0) * r.width());
      for (std::ptrdiff_t a = a0; a <= a1; ++a) update(row[a - r.a0]);
    }
  };
  for (const Scratch::BoxFootprint& f : sc.near_boxes) {
    const BlockBox& box = *f.box;
    const double near = (o_W - o_W.cwiseMax(box.lo_W).cwiseMin(box.hi_W)).norm();
    fill(f.rect, sc.t_first, [near](double& x) { x = std::min(x, near); });
  }
  for (const Scratch::BoxFootprint& f : sc.far_boxes) {
    const BlockBox& box = *f.box;
    const double far = (o_W - box.lo_W).cwiseAbs().cwiseMax((o_W - box.hi_W).cwiseAbs()).norm();
    fill(f.rect, sc.t_last, [far](double& x) { x = std::max(x, far); });
  }
  return true;
}

std::int64_t RearSideInformationGain::gainWith(const Eigen::Isometry3d& T_W_C,
                                               const CameraIntrinsics& in, Scratch& scratch) const {
  // 1. Pixel rectangle of the projected target box (clipped to z >= Config::kNearZ_m so a box straddling
  //    the image plane projects correctly), and the depth range of its corners.
  const Eigen::Isometry3d T_C_W = T_W_C.inverse();
  std::array<Eigen::Vector3d, 8> p_C;
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner_W((c & 1) ? target_box_W_.max_m.x() : target_box_W_.min_m.x(),
                                   (c & 2) ? target_box_W_.max_m.y() : target_box_W_.min_m.y(),
                                   (c & 4) ? target_box_W_.max_m.z() : target_box_W_.min_m.z());
    p_C[static_cast<std::size_t>(c)] = T_C_W * corner_W;
    z_min = std::min(z_min, p_C[static_cast<std::size_t>(c)].z());
    z_max = std::max(z_max, p_C[static_cast<std::size_t>(c)].z());
  }
  if (z_max < Config::kNearZ_m) return 0;  // the box lies behind the camera
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double v_min = u_min, v_max = -u_min;
  const auto project = [&](const Eigen::Vector3d& p) {
    const double u = in.fx_px * p.x() / p.z() + in.cx_px;
    const double v = in.fy_px * p.y() / p.z() + in.cy_px;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  };
  for (const auto& p : p_C)
    if (p.z() >= Config::kNearZ_m) project(p);
  if (z_min < Config::kNearZ_m)
    for (const auto& [a, b] : kBoxEdges) {
      const Eigen::Vector3d& pa = p_C[a];
      const Eigen::Vector3d& pb = p_C[b];
      if ((pa.z() < Config::kNearZ_m) != (pb.z() < Config::kNearZ_m))
        project(pa + (Config::kNearZ_m - pa.z()) / (pb.z() - pa.z()) * (pb - pa));
    }
  // Clamp before rounding so near-plane points cannot overflow anything.
  const auto rnd = [](double x) { return std::nearbyint(std::clamp(x, -1e9, 1e9)); };
  const double u_lo = std::max(0.0, rnd(u_min));
  const double u_hi = std::min(static_cast<double>(in.width_px - 1), rnd(u_max));
  const double v_lo = std::max(0.0, rnd(v_min));
  const double v_hi = std::min(static_cast<double>(in.height_px - 1), rnd(v_max));
  if (u_lo > u_hi || v_lo > v_hi) return 0;  // the box projects outside the image

  // 2. Ray samples t_n = t_min + n t_step, n < n_samples (exactly the loop condition).
  const double t_min = std::max(0.0, z_min - config_.ray_start_before_box_m);
  const double t_max = z_max + config_.ray_end_after_box_m;
  const double t_step = config_.march_step_voxels * voxel_m_;
  if (!(t_min < t_max)) return 0;
  auto n_samples = static_cast<std::int64_t>(std::ceil((t_max - t_min) / t_step));
  while (n_samples > 0 && t_min + static_cast<double>(n_samples - 1) * t_step >= t_max) --n_samples;
  while (t_min + static_cast<double>(n_samples) * t_step < t_max) ++n_samples;

  const Eigen::Vector2d step =
      informationGainPixelStep(config_, in, voxel_m_, target_box_W_, T_W_C.translation());
  const Eigen::Matrix3d R_W_C = T_W_C.linear();
  // Offset grid coordinates (rule 3): marched samples lie within one sample (<= 8 voxels) of the
  // grid, so they are positive and truncation is their floor.
  const double off = Config::kGridOffset;
  const Eigen::Vector3d go = ((T_W_C.translation() - origin_W_) / voxel_m_).array() + off;
  const Eigen::Vector3d grid_lo = Eigen::Vector3d::Constant(off);
  const Eigen::Vector3d grid_hi = Eigen::Vector3d::Constant(off + res_);
  const Eigen::Vector3d count_lo = count_lo_.cast<double>().array() + off;
  const Eigen::Vector3d count_hi = (count_hi_ + Eigen::Vector3i::Ones()).cast<double>().array() + off;
  const int ioff = static_cast<int>(off);
  const double inv_t_step = 1.0 / t_step;

  Scratch& sc = scratch;
  // The ray lattice (rule 1): columns u_a and rows v_b, and their pixel ray components as
  // CameraIntrinsics::pixelRay computes them.
  sc.col_u.clear();
  sc.ray_x.clear();
  for (std::int64_t a = 0;; ++a) {
    const double u = u_lo + static_cast<double>(a) * step.x();
    if (u > u_hi) break;
    sc.col_u.push_back(u);
    sc.ray_x.push_back((u - in.cx_px) / in.fx_px);
  }
  sc.row_v.clear();
  sc.ray_y.clear();
  for (std::int64_t b = 0;; ++b) {
    const double v = v_lo + static_cast<double>(b) * step.y();
    if (v > v_hi) break;
    sc.row_v.push_back(v);
    sc.ray_y.push_back((v - in.cy_px) / in.fy_px);
  }
  const std::size_t n_cols = sc.col_u.size(), n_rows = sc.row_v.size();
  // Ray parameters of the samples, t_n = t_min + n t_step as rule 2 writes it.
  sc.t.resize(static_cast<std::size_t>(n_samples));
  for (std::int64_t n = 0; n < n_samples; ++n)
    sc.t[static_cast<std::size_t>(n)] = t_min + static_cast<double>(n) * t_step;

  const double* const tn = sc.t.data();
  const std::uint8_t* const cls = cls_.data();
  std::uint64_t* const visited = sc.visited.data();
  std::fill(sc.visited.begin(), sc.visited.end(), 0);
  std::int64_t count = 0;

  // Grid-unit direction of the ray through lattice point (a, b), exactly as rules 2-3 write it
  // (the reference's arithmetic, so the samples are bit for bit the same).
  const auto direction = [&](std::size_t a, std::size_t b) -> Eigen::Vector3d {
    const Eigen::Vector3d d_C(sc.ray_x[a], sc.ray_y[b], 1.0);
    const Eigen::Vector3d d_W = R_W_C * d_C.normalized();
    return d_W / voxel_m_;
  };
  // Rules 3-5 on samples n_lo .. n_hi of one ray; every sample before n_lo must be negative and
  // uncountable (outside the grid, or known to lie in no positive or countable voxel).
  const auto march = [&](const Eigen::Vector3d& gd, std::int64_t n_lo, std::int64_t n_hi) {
    count += marchRay(cls, static_cast<unsigned>(res_), tn, go, gd, ioff, n_lo, n_hi, visited);
  };

  // Ray ranges from the blocks (see the constructor): a sample in a positive or countable voxel
  // lies in some block's box of such voxels, a countable one in a block's box of countable
  // voxels. A box wholly in front of the camera images into the rectangle of its projected
  // corners, and its points lie between the box's nearest and farthest distance from the camera
  // centre, which is the ray parameter t of a point on a ray (unit direction). So per ray:
  // t_first = the least nearest distance over the boxes of interesting voxels whose rectangle
  // holds the ray's pixel, t_last = the largest farthest distance over the countable boxes; a
  // ray under no countable box cannot count, samples before t_first are negative and
  // uncountable, samples after t_last cannot count. (The boxes are grown by 1e-6 voxel and the
  // ranges by a sample, far above the rounding of the ray arithmetic.)
  const std::size_t n_rays = n_cols * n_rows;
  const RayLattice lattice{T_C_W, T_W_C.translation(), u_lo, v_lo, step, n_cols, n_rows};
  if (n_rays <= kMaxSplatRays && splatRayRanges(lattice, in, sc)) {
    // Rays to march with their sample ranges, then their directions (a tight loop, so the
    // divisions of consecutive rays overlap), then the marches. Rays outside the countable
    // footprints' rectangle lie under no countable box: t_last = -inf there.
    // Locals, not scratch members: the job stores cannot change them, so they stay in registers.
    const Scratch::Rect r = sc.rect;
    const double* const first = sc.t_first.data();
    const double* const last = sc.t_last.data();
    sc.jobs.clear();
    for (std::ptrdiff_t b = r.b0; b <= r.b1; ++b)
      for (std::ptrdiff_t a = r.a0; a <= r.a1; ++a) {
        const auto cell = static_cast<std::size_t>((b - r.b0) * r.width() + (a - r.a0));
        const double t_last = last[cell];
        if (t_last == -std::numeric_limits<double>::infinity()) continue;
        const double t_first = first[cell];
        const std::int64_t n_lo = std::max<std::int64_t>(0, floorIndex((t_first - t_min) * inv_t_step) - 1);
        const std::int64_t n_hi =
            std::min<std::int64_t>(n_samples - 1, floorIndex((t_last - t_min) * inv_t_step) + 1);
        if (n_lo > n_hi) continue;
        sc.jobs.push_back({Eigen::Vector3d::Zero(), n_lo, n_hi, static_cast<std::size_t>(a),
                           static_cast<std::size_t>(b)});
      }
    for (Scratch::RayJob& job : sc.jobs) job.gd = direction(job.a, job.b);
    for (const Scratch::RayJob& job : sc.jobs) march(job.gd, job.n_lo, job.n_hi);
    return count;
  }

  // Otherwise (a box reaches behind the near plane, or a huge lattice): slab tests per ray.
  // Pixel culling first: the image rectangle of the countable region's box, one pixel wider; a
  // ray outside it cannot reach a countable voxel. Only when that box lies wholly in front.
  double cu_lo = u_lo, cu_hi = u_hi, cv_lo = v_lo, cv_hi = v_hi;
  {
    double pu0 = std::numeric_limits<double>::infinity(), pu1 = -pu0, pv0 = pu0, pv1 = -pu0;
    bool in_front = true;
    for (int c = 0; c < 8 && in_front; ++c) {
      const Eigen::Vector3d g((c & 1) ? count_hi.x() : count_lo.x(),
                              (c & 2) ? count_hi.y() : count_lo.y(),
                              (c & 4) ? count_hi.z() : count_lo.z());
      const Eigen::Vector3d p = T_C_W * (origin_W_ + voxel_m_ * (g.array() - off).matrix());
      if (p.z() < 0.01) {
        in_front = false;
        break;
      }
      const double pu = in.fx_px * p.x() / p.z() + in.cx_px;
      const double pv = in.fy_px * p.y() / p.z() + in.cy_px;
      pu0 = std::min(pu0, pu);
      pu1 = std::max(pu1, pu);
      pv0 = std::min(pv0, pv);
      pv1 = std::max(pv1, pv);
    }
    if (in_front) {
      cu_lo = std::max(cu_lo, pu0 - 1.0);
      cu_hi = std::min(cu_hi, pu1 + 1.0);
      cv_lo = std::max(cv_lo, pv0 - 1.0);
      cv_hi = std::min(cv_hi, pv1 + 1.0);
    }
  }
  for (std::size_t a = 0; a < n_cols; ++a) {
    const double u = sc.col_u[a];
    if (u > cu_hi) break;
    if (u < cu_lo) continue;
    for (std::size_t b = 0; b < n_rows; ++b) {
      const double v = sc.row_v[b];
      if (v > cv_hi) break;
      if (v < cv_lo) continue;
      const Eigen::Vector3d gd = direction(a, b);
      const Eigen::Vector3d inv = gd.cwiseInverse();
      // Rays that never reach a countable voxel cannot score: skip them without marching.
      double c0 = 0, c1 = 0, g0 = 0, g1 = 0;
      if (!clipSlab(go, gd, inv, count_lo, count_hi, c0, c1) || c1 < t_min) continue;
      if (!clipSlab(go, gd, inv, grid_lo, grid_hi, g0, g1)) continue;
      // One sample of slack each side absorbs rounding of the slab parameters; samples before
      // n_lo are outside the grid (they read -1), samples after n_hi cannot count.
      const std::int64_t n_lo = std::max<std::int64_t>(0, floorIndex((g0 - t_min) * inv_t_step) - 1);
      const std::int64_t n_hi =
          std::min<std::int64_t>(n_samples - 1, floorIndex((std::min(g1, c1) - t_min) * inv_t_step) + 1);
      march(gd, n_lo, n_hi);
    }
  }
  return count;
}

std::int64_t rearSideInformationGain(const TsdfVolume& volume, const Aabb& target_box_W,
                                     const Eigen::Isometry3d& T_W_C,
                                     const CameraIntrinsics& intrinsics,
                                     const InformationGainConfig& config) {
  return RearSideInformationGain(volume, target_box_W, config).gain(T_W_C, intrinsics);
}

std::vector<std::int64_t> rearSideInformationGains(const TsdfVolume& volume,
                                                   const Aabb& target_box_W,
                                                   const std::vector<Eigen::Isometry3d>& T_W_C,
                                                   const CameraIntrinsics& intrinsics,
                                                   const InformationGainConfig& config) {
  return RearSideInformationGain(volume, target_box_W, config).gains(T_W_C, intrinsics);
}

}  // namespace apm::core
