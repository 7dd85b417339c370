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
          const Eigen::Vector3i ijk(i, j, k);
          count_lo_ = count_lo_.cwiseMin(ijk);
          count_hi_ = count_hi_.cwiseMax(ijk);
        }
        cls_[n] = c;
      }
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
    std::vector<std::uint64_t> visited(words);
    for (std::size_t n = 0; n < T_W_C.size(); ++n) out[n] = gainWith(T_W_C[n], intrinsics, visited);
    return out;
  }
  // Views handed out one at a time (their costs differ several-fold with distance); each view's
  // count is independent, so results never depend on the thread count or the schedule.
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    std::vector<std::uint64_t> visited(words);
    for (std::size_t n = next.fetch_add(1, std::memory_order_relaxed); n < T_W_C.size();
         n = next.fetch_add(1, std::memory_order_relaxed))
      out[n] = gainWith(T_W_C[n], intrinsics, visited);
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  return out;
}

std::int64_t RearSideInformationGain::gainWith(const Eigen::Isometry3d& T_W_C,
                                               const CameraIntrinsics& in,
                                               std::vector<std::uint64_t>& visited) const {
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
  const auto r = static_cast<std::size_t>(res_);

  // Pixel culling: the image rectangle of the countable region's box, one pixel wider; a ray
  // outside it cannot reach a countable voxel. Only when that box lies wholly in front.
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

  // Pixel ray components per column and row, as CameraIntrinsics::pixelRay computes them.
  std::vector<double> ray_x, ray_y;
  for (std::int64_t a = 0;; ++a) {
    const double u = u_lo + static_cast<double>(a) * step.x();
    if (u > u_hi) break;
    ray_x.push_back((u - in.cx_px) / in.fx_px);
  }
  for (std::int64_t b = 0;; ++b) {
    const double v = v_lo + static_cast<double>(b) * step.y();
    if (v > v_hi) break;
    ray_y.push_back((v - in.cy_px) / in.fy_px);
  }

  std::fill(visited.begin(), visited.end(), 0);
  std::int64_t count = 0;
  for (std::int64_t a = 0;; ++a) {
    const double u = u_lo + static_cast<double>(a) * step.x();
    if (u > u_hi || u > cu_hi) break;
    if (u < cu_lo) continue;
    for (std::int64_t b = 0;; ++b) {
      const double v = v_lo + static_cast<double>(b) * step.y();
      if (v > v_hi || v > cv_hi) break;
      if (v < cv_lo) continue;
      // Direction and grid-unit vectors exactly as rule 2-3 writes them (the reference's
      // arithmetic, so the samples are bit for bit the same).
      const Eigen::Vector3d d_C(ray_x[static_cast<std::size_t>(a)], ray_y[static_cast<std::size_t>(b)], 1.0);
      const Eigen::Vector3d d_W = R_W_C * d_C.normalized();
      const Eigen::Vector3d gd = d_W / voxel_m_;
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
      bool have_prev = n_lo > 0;
      std::uint8_t prev_neg = kNegative;
      for (std::int64_t n = n_lo; n <= n_hi; ++n) {
        const double t = t_min + static_cast<double>(n) * t_step;
        const int i = static_cast<int>(go.x() + t * gd.x()) - ioff;
        const int j = static_cast<int>(go.y() + t * gd.y()) - ioff;
        const int k = static_cast<int>(go.z() + t * gd.z()) - ioff;
        std::uint8_t c = kNegative;
        std::size_t idx = 0;
        if (static_cast<unsigned>(i) < r && static_cast<unsigned>(j) < r &&
            static_cast<unsigned>(k) < r) {
          idx = (static_cast<std::size_t>(i) * r + static_cast<std::size_t>(j)) * r +
                static_cast<std::size_t>(k);
          c = cls_[idx];
        }
        const std::uint8_t neg = c & kNegative;
        if (have_prev && neg != prev_neg) break;  // first sign flip: this sample is past the cut
        if (c & kCountable) {
          std::uint64_t& word = visited[idx >> 6];
          const std::uint64_t bit = std::uint64_t{1} << (idx & 63);
          count += (word & bit) == 0 ? 1 : 0;
          word |= bit;
        }
        prev_neg = neg;
        have_prev = true;
      }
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
