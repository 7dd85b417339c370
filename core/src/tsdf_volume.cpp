#include "apm/core/tsdf_volume.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace apm::core {

std::string TsdfVolumeConfig::validate() const {
  std::ostringstream err;
  if (!(size_m > 0.0) || !std::isfinite(size_m)) err << "size_m must be positive; ";
  if (resolution < 2 || resolution > 512) err << "resolution must be in [2, 512]; ";
  if (!(truncation_m > 0.0) || !std::isfinite(truncation_m))
    err << "truncation_m must be positive; ";
  if (num_threads < 1 || num_threads > 256) err << "num_threads must be in [1, 256]; ";
  return err.str();
}

TsdfVolume::TsdfVolume(const Config& config, const Eigen::Vector3d& origin_W)
    : config_(config), voxel_m_(config.voxelSize_m()), origin_W_(origin_W) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("TsdfVolume::Config: " + err);
  if (!origin_W.allFinite()) throw std::invalid_argument("TsdfVolume: origin_W must be finite");
  const auto r = static_cast<std::size_t>(config_.resolution);
  tsdf_.assign(r * r * r, 0.0f);
  weight_.assign(r * r * r, 0.0f);
  multiplier_intrinsics_.width_px = 0;  // nothing cached yet
}

Eigen::Vector3d TsdfVolume::originForTarget(const Eigen::Vector3d& target_centre_W,
                                            double target_bottom_z_m, double size_m) {
  return {target_centre_W.x() - 0.5 * size_m, target_centre_W.y() - 0.5 * size_m,
          target_bottom_z_m + kOriginAboveBottom_m};
}

void TsdfVolume::reset() {
  std::fill(tsdf_.begin(), tsdf_.end(), 0.0f);
  std::fill(weight_.begin(), weight_.end(), 0.0f);
}

void TsdfVolume::reset(const Eigen::Vector3d& origin_W) {
  if (!origin_W.allFinite()) throw std::invalid_argument("TsdfVolume: origin_W must be finite");
  origin_W_ = origin_W;
  reset();
}

std::size_t TsdfVolume::observedCount() const {
  return static_cast<std::size_t>(
      std::count_if(weight_.begin(), weight_.end(), [](float w) { return w > 0.0f; }));
}

void TsdfVolume::setData(std::vector<float> tsdf, std::vector<float> weight) {
  if (tsdf.size() != voxelCount() || weight.size() != voxelCount())
    throw std::invalid_argument("TsdfVolume::setData: expected " + std::to_string(voxelCount()) +
                                " voxels");
  for (std::size_t n = 0; n < tsdf.size(); ++n) {
    if (!std::isfinite(tsdf[n]) || tsdf[n] < -1.0f || tsdf[n] > 1.0f)
      throw std::invalid_argument("TsdfVolume::setData: tsdf value out of [-1, 1] at index " +
                                  std::to_string(n));
    if (!std::isfinite(weight[n]) || weight[n] < 0.0f)
      throw std::invalid_argument("TsdfVolume::setData: negative or non-finite weight at index " +
                                  std::to_string(n));
  }
  tsdf_ = std::move(tsdf);
  weight_ = std::move(weight);
}

Eigen::Vector3i TsdfVolume::worldToVoxel(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d g = (p_W - origin_W_) / voxel_m_;
  return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
          static_cast<int>(std::floor(g.z()))};
}

bool TsdfVolume::containsWorld(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d g = (p_W - origin_W_) / config_.size_m;
  return (g.array() >= 0.0).all() && (g.array() < 1.0).all();
}

double TsdfVolume::sampleTsdf(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d g = worldToGrid(p_W);
  if (!g.allFinite()) return -1.0;
  const int r = config_.resolution;
  if ((g.array() < -0.5).any() || (g.array() > r - 0.5).any()) return -1.0;
  const int i0 = static_cast<int>(std::floor(g.x()));
  const int j0 = static_cast<int>(std::floor(g.y()));
  const int k0 = static_cast<int>(std::floor(g.z()));
  const double fx = g.x() - i0, fy = g.y() - j0, fz = g.z() - k0;
  double acc = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int di = c >> 2, dj = (c >> 1) & 1, dk = c & 1;
    const double w = (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy) * (dk ? fz : 1.0 - fz);
    if (w == 0.0) continue;
    acc += w * tsdfOrUnobserved(i0 + di, j0 + dj, k0 + dk);
  }
  return acc;
}

void TsdfVolume::updateMultiplier(const CameraIntrinsics& in) {
  if (in == multiplier_intrinsics_ && !multiplier_.empty()) return;
  // Open3D's CreateDepthToCameraDistanceMultiplierFloatImage, in float like Open3D.
  const float fx_inv = 1.0f / static_cast<float>(in.fx_px);
  const float fy_inv = 1.0f / static_cast<float>(in.fy_px);
  const float cx = static_cast<float>(in.cx_px);
  const float cy = static_cast<float>(in.cy_px);
  multiplier_.resize(static_cast<std::size_t>(in.width_px) * static_cast<std::size_t>(in.height_px));
  std::vector<float> xx(static_cast<std::size_t>(in.width_px));
  for (int u = 0; u < in.width_px; ++u) {
    const float x = (static_cast<float>(u) - cx) * fx_inv;
    xx[static_cast<std::size_t>(u)] = x * x;
  }
  for (int v = 0; v < in.height_px; ++v) {
    const float y = (static_cast<float>(v) - cy) * fy_inv;
    float* row = multiplier_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px);
    for (int u = 0; u < in.width_px; ++u) row[u] = std::sqrt(xx[static_cast<std::size_t>(u)] + y * y + 1.0f);
  }
  multiplier_intrinsics_ = in;
}

void TsdfVolume::integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                           const Eigen::Isometry3d& T_W_C) {
  if (const std::string err = intrinsics.validate(); !err.empty())
    throw std::invalid_argument("TsdfVolume::integrate: intrinsics: " + err);
  if (depth.width_px != intrinsics.width_px || depth.height_px != intrinsics.height_px ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width_px) *
                                  static_cast<std::size_t>(depth.height_px))
    throw std::invalid_argument("TsdfVolume::integrate: depth image size does not match intrinsics");
  if (!T_W_C.matrix().allFinite())
    throw std::invalid_argument("TsdfVolume::integrate: T_W_C must be finite");
  updateMultiplier(intrinsics);
  const Eigen::Isometry3d T_C_W = T_W_C.inverse();
  const int r = config_.resolution;
  const int threads = std::min(config_.num_threads, r);
  if (threads <= 1) {
    integrateSlab(0, r, depth, intrinsics, T_C_W);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {
    const int b = r * t / threads, e = r * (t + 1) / threads;
    pool.emplace_back([this, b, e, &depth, &intrinsics, &T_C_W] {
      integrateSlab(b, e, depth, intrinsics, T_C_W);
    });
  }
  integrateSlab(0, r / threads, depth, intrinsics, T_C_W);
  for (auto& th : pool) th.join();
}

namespace {

// Restricts [lo, hi] (inclusive k range) to where a + b * k >= 0 holds, conservatively
// (one voxel of slack each way; the exact per-voxel tests still run inside the range).
void clipLinear(double a, double b, int& lo, int& hi) {
  if (b == 0.0) {
    if (a < 0.0) hi = lo - 1;
    return;
  }
  const double k0 = -a / b;
  if (!std::isfinite(k0)) return;
  if (b > 0.0) {
    if (k0 > hi + 1.0) { hi = lo - 1; return; }
    lo = std::max(lo, static_cast<int>(std::floor(k0)) - 1);
  } else {
    if (k0 < lo - 1.0) { hi = lo - 1; return; }
    hi = std::min(hi, static_cast<int>(std::ceil(k0)) + 1);
  }
}

}  // namespace

void TsdfVolume::integrateSlab(int i_begin, int i_end, const DepthImage& depth,
                               const CameraIntrinsics& in, const Eigen::Isometry3d& T_C_W) {
  const int r = config_.resolution;
  const int W = in.width_px;
  const float fx = static_cast<float>(in.fx_px), fy = static_cast<float>(in.fy_px);
  const float cx = static_cast<float>(in.cx_px), cy = static_cast<float>(in.cy_px);
  const float safe_w = static_cast<float>(in.width_px) - 0.0001f;
  const float safe_h = static_cast<float>(in.height_px) - 0.0001f;
  const float trunc = static_cast<float>(config_.truncation_m);
  const float trunc_inv = 1.0f / trunc;
  const Eigen::Matrix3d R = T_C_W.linear();
  const Eigen::Vector3d t = T_C_W.translation();
  const Eigen::Vector3d step_d = R.col(2) * voxel_m_;  // camera-frame step per k
  const float sx = static_cast<float>(step_d.x()), sy = static_cast<float>(step_d.y()),
              sz = static_cast<float>(step_d.z());
  const float w_f = static_cast<float>(W);
  std::vector<int> pix_buf(static_cast<std::size_t>(r));
  std::vector<float> z_buf(static_cast<std::size_t>(r));
  std::vector<float> d_buf(static_cast<std::size_t>(r));
  std::vector<float> mul_buf(static_cast<std::size_t>(r));
  const float* dep = depth.depth_m.data();
  const float* mul = multiplier_.data();
  float* tsdf = tsdf_.data();
  float* weight = weight_.data();
  // Frustum half-space constants (see clipLinear): u_f >= 1e-4, u_f < W - 1e-4, same for v.
  const double cu_lo = in.cx_px + 0.5 - 1e-4, cu_hi = in.width_px - 1e-4 - in.cx_px - 0.5;
  const double cv_lo = in.cy_px + 0.5 - 1e-4, cv_hi = in.height_px - 1e-4 - in.cy_px - 0.5;

  for (int i = i_begin; i < i_end; ++i) {
    for (int j = 0; j < r; ++j) {
      const Eigen::Vector3d p_W =
          origin_W_ + voxel_m_ * Eigen::Vector3d(i + 0.5, j + 0.5, 0.5);
      const Eigen::Vector3d b = R * p_W + t;  // camera point of voxel (i, j, 0)
      // Frustum half-spaces a + b * k >= 0 along the column; a linear function is non-negative
      // on the whole column if it is at both ends, so the common case needs no clipping.
      const double ca[5] = {b.z() - 1e-6, b.x() * in.fx_px + cu_lo * b.z(),
                            cu_hi * b.z() - b.x() * in.fx_px, b.y() * in.fy_px + cv_lo * b.z(),
                            cv_hi * b.z() - b.y() * in.fy_px};
      const double cb[5] = {step_d.z(), step_d.x() * in.fx_px + cu_lo * step_d.z(),
                            cu_hi * step_d.z() - step_d.x() * in.fx_px,
                            step_d.y() * in.fy_px + cv_lo * step_d.z(),
                            cv_hi * step_d.z() - step_d.y() * in.fy_px};
      int lo = 0, hi = r - 1;
      bool inside = true;
      for (int c = 0; c < 5; ++c) inside = inside && ca[c] >= 0.0 && ca[c] + cb[c] * (r - 1) >= 0.0;
      if (!inside)
        for (int c = 0; c < 5; ++c) clipLinear(ca[c], cb[c], lo, hi);
      lo = std::max(lo, 0);
      hi = std::min(hi, r - 1);
      if (lo > hi) continue;
      const float bx = static_cast<float>(b.x()), by = static_cast<float>(b.y()),
                  bz = static_cast<float>(b.z());
      const std::size_t col = (static_cast<std::size_t>(i) * static_cast<std::size_t>(r) +
                               static_cast<std::size_t>(j)) * static_cast<std::size_t>(r);
      // Pass 1 (branch-free, so the compiler vectorises it): camera depth and pixel index of
      // every voxel of the column, -1 where the voxel does not project into the image.
      const int n = hi - lo + 1;
      int m = 0;
#if defined(__SSE2__)
      {
        // Four voxels at a time; the same operations in the same order as the scalar tail
        // below (no FMA), so both give bit-identical results.
        const __m128 v_bx = _mm_set1_ps(bx), v_by = _mm_set1_ps(by), v_bz = _mm_set1_ps(bz);
        const __m128 v_sx = _mm_set1_ps(sx), v_sy = _mm_set1_ps(sy), v_sz = _mm_set1_ps(sz);
        const __m128 v_fx = _mm_set1_ps(fx), v_fy = _mm_set1_ps(fy);
        const __m128 v_cx = _mm_set1_ps(cx), v_cy = _mm_set1_ps(cy);
        const __m128 v_half = _mm_set1_ps(0.5f), v_one = _mm_set1_ps(1.0f);
        const __m128 v_zero = _mm_setzero_ps(), v_eps = _mm_set1_ps(0.0001f);
        const __m128 v_sw = _mm_set1_ps(safe_w), v_sh = _mm_set1_ps(safe_h);
        const __m128i v_coef = _mm_set1_epi32(1 | (W << 16));
        const __m128 v_lane = _mm_set_ps(3.0f, 2.0f, 1.0f, 0.0f);
        const __m128i v_all = _mm_set1_epi32(-1);
        for (; m + 4 <= n; m += 4) {
          const __m128 kf = _mm_add_ps(_mm_set1_ps(static_cast<float>(lo + m)), v_lane);
          const __m128 z = _mm_add_ps(v_bz, _mm_mul_ps(kf, v_sz));
          const __m128 inv_z = _mm_div_ps(v_one, z);
          const __m128 x = _mm_add_ps(v_bx, _mm_mul_ps(kf, v_sx));
          const __m128 y = _mm_add_ps(v_by, _mm_mul_ps(kf, v_sy));
          const __m128 u_f = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_mul_ps(x, v_fx), inv_z), v_cx), v_half);
          const __m128 v_f = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_mul_ps(y, v_fy), inv_z), v_cy), v_half);
          __m128 ok = _mm_cmpgt_ps(z, v_zero);
          ok = _mm_and_ps(ok, _mm_cmpge_ps(u_f, v_eps));
          ok = _mm_and_ps(ok, _mm_cmplt_ps(u_f, v_sw));
          ok = _mm_and_ps(ok, _mm_cmpge_ps(v_f, v_eps));
          ok = _mm_and_ps(ok, _mm_cmplt_ps(v_f, v_sh));
          // (int)u + (int)v * W with one multiply-add of 16-bit halves (u, v, W < 8192).
          const __m128i u_i = _mm_cvttps_epi32(_mm_and_ps(ok, u_f));
          const __m128i v_i = _mm_cvttps_epi32(_mm_and_ps(ok, v_f));
          const __m128i pix = _mm_madd_epi16(_mm_or_si128(u_i, _mm_slli_epi32(v_i, 16)), v_coef);
          const __m128i ok_i = _mm_castps_si128(ok);
          const __m128i out = _mm_or_si128(_mm_and_si128(ok_i, pix), _mm_andnot_si128(ok_i, v_all));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(pix_buf.data() + m), out);
          _mm_storeu_ps(z_buf.data() + m, z);
        }
      }
#endif
      for (; m < n; ++m) {
        const float kf = static_cast<float>(lo + m);
        const float z = bz + kf * sz;
        const float inv_z = 1.0f / z;
        const float u_f = (bx + kf * sx) * fx * inv_z + cx + 0.5f;
        const float v_f = (by + kf * sy) * fy * inv_z + cy + 0.5f;
        const bool ok = (z > 0.0f) & (u_f >= 0.0001f) & (u_f < safe_w) & (v_f >= 0.0001f) & (v_f < safe_h);
        // Truncation to int = Open3D's (int)u_f; in float, exact (indices < 2^24).
        const float u_i = static_cast<float>(static_cast<int>(ok ? u_f : 0.0f));
        const float v_i = static_cast<float>(static_cast<int>(ok ? v_f : 0.0f));
        pix_buf[static_cast<std::size_t>(m)] = ok ? static_cast<int>(v_i * w_f + u_i) : -1;
        z_buf[static_cast<std::size_t>(m)] = z;
      }
      // Pass 2: depth and ray-length factor of each voxel's pixel (0 depth = skip).
      for (int q = 0; q < n; ++q) {
        const int p = pix_buf[static_cast<std::size_t>(q)];
        d_buf[static_cast<std::size_t>(q)] = p >= 0 ? dep[p] : 0.0f;
        mul_buf[static_cast<std::size_t>(q)] = p >= 0 ? mul[p] : 0.0f;
      }
      // Pass 3: the running average where d > 0 and sdf > -truncation.
      float* t_col = tsdf + col + lo;
      float* w_col = weight + col + lo;
      int q = 0;
#if defined(__SSE2__)
      {
        const __m128 v_trunc = _mm_set1_ps(-trunc), v_tinv = _mm_set1_ps(trunc_inv);
        const __m128 v_one = _mm_set1_ps(1.0f), v_zero = _mm_setzero_ps();
        for (; q + 4 <= n; q += 4) {
          const __m128 d = _mm_loadu_ps(d_buf.data() + q);
          const __m128 sdf = _mm_mul_ps(_mm_sub_ps(d, _mm_loadu_ps(z_buf.data() + q)),
                                        _mm_loadu_ps(mul_buf.data() + q));
          const __m128 ok = _mm_and_ps(_mm_cmpgt_ps(d, v_zero), _mm_cmpgt_ps(sdf, v_trunc));
          if (_mm_movemask_ps(ok) == 0) continue;
          const __m128 value = _mm_min_ps(_mm_mul_ps(sdf, v_tinv), v_one);
          const __m128 t_old = _mm_loadu_ps(t_col + q), w = _mm_loadu_ps(w_col + q);
          const __m128 w1 = _mm_add_ps(w, v_one);
          const __m128 t_new = _mm_div_ps(_mm_add_ps(_mm_mul_ps(t_old, w), value), w1);
          _mm_storeu_ps(t_col + q, _mm_or_ps(_mm_and_ps(ok, t_new), _mm_andnot_ps(ok, t_old)));
          _mm_storeu_ps(w_col + q, _mm_or_ps(_mm_and_ps(ok, w1), _mm_andnot_ps(ok, w)));
        }
      }
#endif
      for (; q < n; ++q) {
        const float d = d_buf[static_cast<std::size_t>(q)];
        if (!(d > 0.0f)) continue;  // also rejects NaN
        const float sdf = (d - z_buf[static_cast<std::size_t>(q)]) * mul_buf[static_cast<std::size_t>(q)];
        if (sdf > -trunc) {
          const float value = std::min(sdf * trunc_inv, 1.0f);
          const float w = w_col[q];
          t_col[q] = (t_col[q] * w + value) / (w + 1.0f);
          w_col[q] = w + 1.0f;
        }
      }
    }
  }
}

}  // namespace apm::core
