#include "apm/core/antipodal_grasp_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "apm/core/voxel_filters.hpp"

namespace apm::core {

namespace {

// Read-only view of the TSDF storage with the lookups the detector needs, inlined. Besides the
// volume's arrays it keeps a copy of the observed TSDF values padded by kPad voxels on every
// side, NaN where unobserved or outside the grid: interpolation and gradients read it without
// bounds or weight checks (each read gives the value or the verdict the checks would).
class Grid {
 public:
  static constexpr int kPad = 2;

  // padded: a buffer for the padded copy (reused across detections).
  Grid(const TsdfVolume& v, std::vector<float>& padded)
      : tsdf_(v.tsdfData().data()), weight_(v.weightData().data()), r_(v.resolution()),
        voxel_(v.voxelSize_m()), inv_voxel_(1.0 / v.voxelSize_m()), origin_(v.origin_W()) {
    pr_ = r_ + 2 * kPad;
    ps_i_ = static_cast<std::ptrdiff_t>(pr_) * pr_;
    ps_j_ = pr_;
    padded.assign(static_cast<std::size_t>(ps_i_) * static_cast<std::size_t>(pr_),
                  std::numeric_limits<float>::quiet_NaN());
    for (int i = 0; i < r_; ++i)
      for (int j = 0; j < r_; ++j) {
        const std::size_t n0 = index(i, j, 0);
        float* out = padded.data() + pindex(i, j, 0);
        for (int k = 0; k < r_; ++k)
          if (weight_[n0 + static_cast<std::size_t>(k)] > 0.0f) out[k] = tsdf_[n0 + static_cast<std::size_t>(k)];
      }
    padded_ = padded.data();
    // Per cell (min corner in the padded copy, up to r + kPad - 2): 1 if all 8 corners read
    // negative with unobserved as -1 (NaN or < 0), by three passes of pairwise ANDs.
    std::vector<std::uint8_t>& cell = cellBuffer();
    cell.resize(padded.size());
    for (std::size_t n = 0; n < padded.size(); ++n) cell[n] = !(padded[n] >= 0.0f) ? 1 : 0;
    const std::array<std::ptrdiff_t, 3> strides = {1, ps_j_, ps_i_};
    for (const std::ptrdiff_t st : strides)
      for (std::size_t n = 0; n + static_cast<std::size_t>(st) < cell.size(); ++n)
        cell[n] = static_cast<std::uint8_t>(cell[n] & cell[n + static_cast<std::size_t>(st)]);
    cell_negative_ = cell.data();
  }
  // True if the trilinear sample<true> at p_W is certainly negative: all 8 corners of its cell
  // read negative (observed < 0, or unobserved = -1), so the weighted sum (weights >= 0, the
  // largest >= 1/8) is < 0.
  [[nodiscard]] bool surelyNegative(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d g = toGrid(p_W);
    const int i0 = static_cast<int>(std::floor(g.x())), j0 = static_cast<int>(std::floor(g.y())),
              k0 = static_cast<int>(std::floor(g.z()));
    if (!inPadded(i0, j0, k0) || !inPadded(i0 + 1, j0 + 1, k0 + 1)) return false;
    return cell_negative_[pindex(i0, j0, k0)] != 0;
  }
  // Index into the padded copy of voxel (i, j, k), for -kPad <= i, j, k < r + kPad.
  [[nodiscard]] std::ptrdiff_t pindex(int i, int j, int k) const {
    return (i + kPad) * ps_i_ + (j + kPad) * ps_j_ + (k + kPad);
  }
  [[nodiscard]] bool inPadded(int i, int j, int k) const {
    return i >= -kPad && j >= -kPad && k >= -kPad && i < r_ + kPad && j < r_ + kPad && k < r_ + kPad;
  }
  // The padded copy's value (NaN: unobserved or outside).
  [[nodiscard]] float paddedValue(std::ptrdiff_t p) const { return padded_[p]; }
  [[nodiscard]] std::ptrdiff_t paddedStrideI() const { return ps_i_; }
  [[nodiscard]] std::ptrdiff_t paddedStrideJ() const { return ps_j_; }

  [[nodiscard]] int r() const { return r_; }
  [[nodiscard]] double voxel() const { return voxel_; }
  [[nodiscard]] bool inBounds(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < r_ && j < r_ && k < r_;
  }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    const auto r = static_cast<std::size_t>(r_);
    return (static_cast<std::size_t>(i) * r + static_cast<std::size_t>(j)) * r +
           static_cast<std::size_t>(k);
  }
  [[nodiscard]] bool observed(std::size_t n) const { return weight_[n] > 0.0f; }
  [[nodiscard]] float tsdf(std::size_t n) const { return tsdf_[n]; }
  // Continuous grid coordinates (voxel centres at integers).
  [[nodiscard]] Eigen::Vector3d toGrid(const Eigen::Vector3d& p_W) const {
    return (p_W - origin_) * inv_voxel_ - Eigen::Vector3d::Constant(0.5);
  }
  [[nodiscard]] Eigen::Vector3d centre(int i, int j, int k) const {
    return origin_ + voxel_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }

  // Trilinear interpolation. unobserved_as_inside: unobserved voxels (and outside the grid) read
  // -1, like TsdfVolume::sampleTsdf. Otherwise only observed voxels are interpolated (weights
  // renormalised) and `observed` returns the share of the weight they carry.
  template <bool unobserved_as_inside>
  double sample(const Eigen::Vector3d& p_W, double* observed = nullptr) const {
    const Eigen::Vector3d g = toGrid(p_W);
    const double fi = std::floor(g.x()), fj = std::floor(g.y()), fk = std::floor(g.z());
    const int i0 = static_cast<int>(fi), j0 = static_cast<int>(fj), k0 = static_cast<int>(fk);
    const double fx = g.x() - fi, fy = g.y() - fj, fz = g.z() - fk;
    double acc = 0.0, w_obs = 0.0;
    if (inPadded(i0, j0, k0) && inPadded(i0 + 1, j0 + 1, k0 + 1)) {
      // The same sums in the same order from the padded copy (an unobserved corner adds
      // w * -1.0, which is the same as subtracting w).
      const float* base = padded_ + pindex(i0, j0, k0);
      for (int c = 0; c < 8; ++c) {
        const int di = c >> 2, dj = (c >> 1) & 1, dk = c & 1;
        const double w = (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy) * (dk ? fz : 1.0 - fz);
        const float v = base[di * ps_i_ + dj * ps_j_ + dk];
        if constexpr (unobserved_as_inside) {
          acc += w * (v == v ? static_cast<double>(v) : -1.0);
        } else if (v == v) {
          acc += w * v;
          w_obs += w;
        }
      }
      if constexpr (unobserved_as_inside) {
        return acc;
      } else {
        if (observed) *observed = w_obs;
        return w_obs > 1e-9 ? acc / w_obs : 0.0;
      }
    }
    for (int c = 0; c < 8; ++c) {
      const int di = c >> 2, dj = (c >> 1) & 1, dk = c & 1;
      const double w = (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy) * (dk ? fz : 1.0 - fz);
      const int i = i0 + di, j = j0 + dj, k = k0 + dk;
      if (inBounds(i, j, k)) {
        const std::size_t n = index(i, j, k);
        if (weight_[n] > 0.0f) {
          acc += w * tsdf_[n];
          w_obs += w;
          continue;
        }
      }
      if constexpr (unobserved_as_inside) acc -= w;
    }
    if constexpr (unobserved_as_inside) {
      return acc;
    } else {
      if (observed) *observed = w_obs;
      return w_obs > 1e-9 ? acc / w_obs : 0.0;
    }
  }

  enum class Cell : std::uint8_t { kFree, kUnknown, kOccupied };
  // The voxel nearest to grid coordinates g; outside the grid counts as free (the grid covers
  // the target region only; the height filter keeps the finger base off the table below it, and
  // with it the fingertips unless the approach is steep: grasp_admissibility.hpp).
  [[nodiscard]] Cell nearestCell(const Eigen::Vector3d& g) const {
    const int i = static_cast<int>(std::floor(g.x() + 0.5));
    const int j = static_cast<int>(std::floor(g.y() + 0.5));
    const int k = static_cast<int>(std::floor(g.z() + 0.5));
    if (!inBounds(i, j, k)) return Cell::kFree;
    const float v = padded_[pindex(i, j, k)];  // NaN: unobserved (inside the grid)
    if (!(v == v)) return Cell::kUnknown;
    return v < 0.0f ? Cell::kOccupied : Cell::kFree;
  }

 private:
  const float* tsdf_;
  const float* weight_;
  int r_;
  double voxel_, inv_voxel_;
  Eigen::Vector3d origin_;
  static std::vector<std::uint8_t>& cellBuffer() {
    thread_local std::vector<std::uint8_t> buffer;
    return buffer;
  }
  const float* padded_ = nullptr;
  const std::uint8_t* cell_negative_ = nullptr;
  int pr_ = 0;
  std::ptrdiff_t ps_i_ = 0, ps_j_ = 0;
};

std::vector<float>& paddedGridBuffer() {
  thread_local std::vector<float> buffer;
  return buffer;
}

// A block [lo, hi] (inclusive) of grid voxels with its own x-major storage: the detector's
// volumes only cover the voxels around the target box.
struct Block {
  Eigen::Vector3i lo, hi;
  [[nodiscard]] std::array<int, 3> dims() const {
    return {hi.x() - lo.x() + 1, hi.y() - lo.y() + 1, hi.z() - lo.z() + 1};
  }
  [[nodiscard]] std::size_t size() const {
    const auto d = dims();
    return static_cast<std::size_t>(d[0]) * static_cast<std::size_t>(d[1]) * static_cast<std::size_t>(d[2]);
  }
  [[nodiscard]] bool contains(int i, int j, int k) const {
    return i >= lo.x() && j >= lo.y() && k >= lo.z() && i <= hi.x() && j <= hi.y() && k <= hi.z();
  }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    const auto d = dims();
    return (static_cast<std::size_t>(i - lo.x()) * static_cast<std::size_t>(d[1]) +
            static_cast<std::size_t>(j - lo.y())) * static_cast<std::size_t>(d[2]) +
           static_cast<std::size_t>(k - lo.z());
  }
  [[nodiscard]] Block grown(int margin, int r) const {
    return {(lo.array() - margin).max(0).matrix(), (hi.array() + margin).min(r - 1).matrix()};
  }
};

// Outward surface normals: the TSDF gradient, central differences one voxel apart over observed
// voxels, averaged Sobel-like over the 3 x 3 perpendicular neighbours (weights 4-2-1; a
// projective TSDF at 7.5 mm is noisy voxel to voxel, single differences tilt by 10-15 deg).
// Computed per voxel on first use, interpolated trilinearly in between.
class NormalField {
 public:
  // gradient and state: buffers reused across detections (only state needs clearing: a
  // gradient is read once computed).
  NormalField(const Grid& grid, const Block& block, std::vector<Eigen::Vector3f>& gradient,
              std::vector<std::uint8_t>& state)
      : grid_(grid), block_(block), gradient_(gradient), state_(state) {
    if (gradient_.size() < block.size()) gradient_.resize(block.size());
    state_.assign(block.size(), 0);
  }

  // False where the neighbourhood is too little observed to tell.
  bool normal(const Eigen::Vector3d& p_W, Eigen::Vector3d* n) {
    const Eigen::Vector3d g = grid_.toGrid(p_W);
    const double fi = std::floor(g.x()), fj = std::floor(g.y()), fk = std::floor(g.z());
    const int i0 = static_cast<int>(fi), j0 = static_cast<int>(fj), k0 = static_cast<int>(fk);
    const double fx = g.x() - fi, fy = g.y() - fj, fz = g.z() - fk;
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    double w_valid = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int di = c >> 2, dj = (c >> 1) & 1, dk = c & 1;
      const double w = (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy) * (dk ? fz : 1.0 - fz);
      const Eigen::Vector3f* v = voxelGradient(i0 + di, j0 + dj, k0 + dk);
      if (w == 0.0 || !v) continue;
      acc += w * v->cast<double>();
      w_valid += w;
    }
    if (w_valid < 0.5) return false;
    const double norm = acc.norm();
    if (norm < 1e-9) return false;
    *n = acc / norm;
    return true;
  }

 private:
  const Eigen::Vector3f* voxelGradient(int i, int j, int k) {
    if (!block_.contains(i, j, k)) return nullptr;
    const std::size_t b = block_.index(i, j, k);
    if (state_[b] == 0) {
      state_[b] = compute(i, j, k, &gradient_[b]) ? 1 : 2;
    }
    return state_[b] == 1 ? &gradient_[b] : nullptr;
  }
  // (i, j, k) lies in the grid, so the stencil (at most 2 voxels away) lies in the padded copy;
  // a NaN there is an unobserved or outside voxel, which the stencil skips.
  bool compute(int i, int j, int k, Eigen::Vector3f* out) const {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double observed = 0.0;
    const std::ptrdiff_t centre = grid_.pindex(i, j, k);
    const std::array<std::ptrdiff_t, 3> stride = {grid_.paddedStrideI(), grid_.paddedStrideJ(), 1};
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      const std::ptrdiff_t sa = stride[static_cast<std::size_t>(a)];
      const std::ptrdiff_t sb = stride[static_cast<std::size_t>(b)];
      const std::ptrdiff_t sc = stride[static_cast<std::size_t>(c)];
      for (int u = -1; u <= 1; ++u)
        for (int w = -1; w <= 1; ++w) {
          const std::ptrdiff_t q = centre + u * sb + w * sc;
          const float th = grid_.paddedValue(q + sa), tl = grid_.paddedValue(q - sa);
          if (!(th == th) || !(tl == tl)) continue;
          const double weight = (u ? 1.0 : 2.0) * (w ? 1.0 : 2.0);
          g[a] += weight * (double(th) - double(tl));
          observed += weight;
        }
    }
    if (observed < 0.5 * 3.0 * 16.0) return false;  // half of the stencil's weight observed
    *out = g.cast<float>();
    return true;
  }

  const Grid& grid_;
  Block block_;
  std::vector<Eigen::Vector3f>& gradient_;
  std::vector<std::uint8_t>& state_;  // 0 not computed, 1 valid, 2 invalid
};

// Buffers of one thread's detections, kept between calls: the volumes are large (a NormalField
// over most of the grid, one quality volume per sector) and freshly allocated pages cost more
// than the detection's arithmetic on them.
struct DetectBuffers {
  std::vector<Eigen::Vector3f> gradient;
  std::vector<std::uint8_t> state, near_surface, valid;
  std::vector<std::vector<float>> raw;
  std::vector<std::vector<int>> label;
  std::vector<bool> raw_used;
};
DetectBuffers& detectBuffers() {
  thread_local DetectBuffers buffers;
  return buffers;
}

// Distance from `start` along unit `dir` to where the TSDF (unobserved = inside) turns
// non-negative: marched from `from` in steps of `step` up to `max`, the crossing step bisected
// three times and interpolated linearly. -1 if the start is not inside (TSDF >= 0 at `from`) or
// no exit lies within `max`.
// (Samples in a cell whose 8 corners all read negative are negative, so the march passes them
// without interpolating; the last one before the crossing is interpolated when it is needed.)
double exitDistance(const Grid& grid, const Eigen::Vector3d& start, const Eigen::Vector3d& dir,
                    double from, double max, double step) {
  double s_prev = from;
  double f_prev = grid.sample<true>(start + s_prev * dir);
  if (!(f_prev < 0.0)) return -1.0;
  bool f_prev_known = true;
  for (double s = s_prev + step; s <= max + step; s += step) {
    const Eigen::Vector3d p = start + s * dir;
    if (grid.surelyNegative(p)) {
      s_prev = s;
      f_prev_known = false;
      continue;
    }
    double f = grid.sample<true>(p);
    if (f < 0.0) {
      s_prev = s;
      f_prev = f;
      f_prev_known = true;
      continue;
    }
    if (!f_prev_known) f_prev = grid.sample<true>(start + s_prev * dir);
    double s_hi = s;
    for (int bisect = 0; bisect < 3; ++bisect) {
      const double s_mid = 0.5 * (s_prev + s_hi);
      const double f_mid = grid.sample<true>(start + s_mid * dir);
      if (f_mid < 0.0) {
        s_prev = s_mid;
        f_prev = f_mid;
      } else {
        s_hi = s_mid;
        f = f_mid;
      }
    }
    const double d = s_prev + (s_hi - s_prev) * (-f_prev) / (f - f_prev);
    return d <= max ? d : -1.0;
  }
  return -1.0;
}

// Share of a 3 x 3 patch around contact p (tangent to n) where the surface is observed: inside
// (one voxel along -n) observed negative and outside observed positive. Unobserved patch points
// earn `unobserved_credit`; points where the face has ended (no sign change) earn nothing.
double contactSupport(const Grid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                      double spacing_m, double unobserved_credit) {
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  const Eigen::Vector3d h = grid.voxel() * n;
  double score = 0.0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) {
      const Eigen::Vector3d q = p + spacing_m * (a * t1 + b * t2);
      double obs_in = 0.0, obs_out = 0.0;
      const double in = grid.sample<false>(q - h, &obs_in);
      const double out = grid.sample<false>(q + h, &obs_out);
      if (obs_in < 0.5 || obs_out < 0.5)
        score += unobserved_credit;
      else if (in < 0.0 && out > 0.0)
        score += 1.0;
    }
  return score / 9.0;
}

// Points on the surface of a box (centre, half extents in G), at most `spacing` apart.
void addBoxHull(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double spacing,
                std::vector<Eigen::Vector3d>* out) {
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a)
    n[static_cast<std::size_t>(a)] = std::max(2, static_cast<int>(std::ceil(2.0 * half[a] / spacing)) + 1);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const bool hull = i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1;
        if (!hull) continue;
        const Eigen::Vector3d t(double(i) / (n[0] - 1), double(j) / (n[1] - 1), double(k) / (n[2] - 1));
        out->push_back(centre - half + 2.0 * half.cwiseProduct(t));
      }
}

// Exact check of a returned grasp: no occupied voxel centre inside any gripper box.
bool penetratesOccupied(const Grid& grid, const Eigen::Isometry3d& T_W_G, const GripperModel& gripper) {
  for (const OrientedBox& box : gripperBoxes(T_W_G, gripper)) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 4) ? 1.0 : -1.0, (c & 2) ? 1.0 : -1.0, (c & 1) ? 1.0 : -1.0);
      const Eigen::Vector3d g = grid.toGrid(box.T_W_B * corner.cwiseProduct(box.half_extents_m));
      lo = lo.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    const int r = grid.r();
    const auto from = [&](double v) { return std::clamp(static_cast<int>(std::ceil(v)), 0, r); };
    const auto to = [&](double v) { return std::clamp(static_cast<int>(std::floor(v)), -1, r - 1); };
    for (int i = from(lo.x()); i <= to(hi.x()); ++i)
      for (int j = from(lo.y()); j <= to(hi.y()); ++j)
        for (int k = from(lo.z()); k <= to(hi.z()); ++k) {
          const std::size_t n = grid.index(i, j, k);
          if (grid.observed(n) && grid.tsdf(n) < 0.0f && box.contains(grid.centre(i, j, k)))
            return true;
        }
  }
  return false;
}

// The same set as dilateCube (voxel_filters.hpp): every voxel within Chebyshev distance radius
// of a set voxel becomes 1, the others 0; per axis in turn, a window count from prefix sums.
void dilateCubeLinear(std::vector<std::uint8_t>& mask, const std::array<int, 3>& dims, int radius) {
  if (radius <= 0) return;
  const auto nx = static_cast<std::size_t>(dims[0]), ny = static_cast<std::size_t>(dims[1]),
             nz = static_cast<std::size_t>(dims[2]);
  const std::array<std::size_t, 3> n = {nx, ny, nz};
  const std::array<std::size_t, 3> stride = {ny * nz, nz, 1};
  std::vector<int> count(std::max({nx, ny, nz}) + 1);
  const auto rad = static_cast<std::size_t>(radius);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::size_t a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const std::size_t len = n[axis], s = stride[axis];
    for (std::size_t a = 0; a < n[a1]; ++a)
      for (std::size_t b = 0; b < n[a2]; ++b) {
        std::uint8_t* line = mask.data() + a * stride[a1] + b * stride[a2];
        count[0] = 0;
        for (std::size_t x = 0; x < len; ++x) count[x + 1] = count[x] + (line[x * s] != 0 ? 1 : 0);
        if (count[len] == 0) continue;
        for (std::size_t x = 0; x < len; ++x) {
          const std::size_t lo = x > rad ? x - rad : 0, hi = std::min(len, x + rad + 1);
          line[x * s] = count[hi] > count[lo] ? 1 : 0;
        }
      }
  }
}

// Approaches steeper than this (|z_W.z|, 60 deg from horizontal) share one sector: their
// azimuth says little.
constexpr double kSteepApproachZ = 0.866;

struct Pair {
  Eigen::Vector3d centre_W;
  Eigen::Vector3d closing_W;  // y
  double width_m;
  double bound;               // quality before clearance (an upper bound of the final quality)
};

struct Candidate {
  Eigen::Isometry3d T_W_G;
  double quality;
  double width_m;
};

}  // namespace

std::string AntipodalGraspDetectorConfig::validate() const {
  std::ostringstream err;
  err << gripper.validate();
  if (!(friction_coefficient > 0.0) || !std::isfinite(friction_coefficient))
    err << "friction_coefficient must be positive; ";
  if (!(min_width_m >= 0.0) || !(min_width_m < gripper.maxWidth_m()))
    err << "min_width_m must be in [0, gripper max width); ";
  if (approach_count < 1 || approach_count > 360) err << "approach_count must be in [1, 360]; ";
  if (!(support_spacing_vox > 0.0) || !std::isfinite(support_spacing_vox))
    err << "support_spacing_vox must be positive; ";
  if (!(unobserved_surface_credit >= 0.0 && unobserved_surface_credit <= 1.0))
    err << "unobserved_surface_credit must be in [0, 1]; ";
  if (const std::string e = target_segmentation.validate(); !e.empty())
    err << "target_segmentation: " << e << "; ";
  if (!(body_sample_spacing_vox > 0.05 && body_sample_spacing_vox <= 4.0))
    err << "body_sample_spacing_vox must be in (0.05, 4]; ";
  if (label_radius_vox < 0 || label_radius_vox > 4) err << "label_radius_vox must be in [0, 4]; ";
  if (!(smoothing_sigma_vox >= 0.0 && smoothing_sigma_vox <= 8.0))
    err << "smoothing_sigma_vox must be in [0, 8]; ";
  if (!(mask_distance_m >= 0.0) || !std::isfinite(mask_distance_m))
    err << "mask_distance_m must be >= 0; ";
  if (!(quality_threshold >= 0.0 && quality_threshold <= 1.0))
    err << "quality_threshold must be in [0, 1]; ";
  if (nms_size_vox < 1 || nms_size_vox > 15) err << "nms_size_vox must be in [1, 15]; ";
  if (!std::isfinite(min_height_above_origin_m)) err << "min_height_above_origin_m must be finite; ";
  if (!(table_clearance_m >= 0.0 && table_clearance_m < 0.1))
    err << "table_clearance_m must be in [0, 0.1); ";
  if (!(max_approach_up_z >= -1.0 && max_approach_up_z <= 1.0))
    err << "max_approach_up_z must be in [-1, 1]; ";
  if (!(top_grasp_min_down_z >= 0.0 && top_grasp_min_down_z <= 1.0))
    err << "top_grasp_min_down_z must be in [0, 1]; ";
  if (approach_sectors < 1 || approach_sectors > 64) err << "approach_sectors must be in [1, 64]; ";
  if (surface_stride < 1) err << "surface_stride must be >= 1; ";
  return err.str();
}

AntipodalGraspDetector::AntipodalGraspDetector(const Config& config) : config_(config) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("AntipodalGraspDetector::Config: " + err);
}

std::vector<Grasp> AntipodalGraspDetector::detect(const TsdfVolume& tsdf,
                                                  const Aabb& target_box_W) const {
  return detect(tsdf, target_box_W, nullptr);
}

std::vector<Grasp> AntipodalGraspDetector::detect(const TsdfVolume& tsdf, const Aabb& target_box_W,
                                                  Detail* detail) const {
  const Config& cfg = config_;
  const Grid grid(tsdf, paddedGridBuffer());
  const int r = grid.r();
  const double voxel = grid.voxel();
  const GripperModel& gripper = cfg.gripper;
  const double max_width = gripper.maxWidth_m();
  const double cone_rad = std::atan(cfg.friction_coefficient);
  const GraspFilters filters{.gripper = gripper,
                             .points = cfg.filter_points,
                             .min_z_W = tsdf.origin_W().z() + cfg.min_height_above_origin_m,
                             .max_approach_up_z = cfg.max_approach_up_z,
                             .reject_top_grasps = cfg.reject_top_grasps,
                             .top_grasp_min_down_z = cfg.top_grasp_min_down_z,
                             .min_gripper_z_W = minGripperZ_W(cfg.table_check, tsdf.origin_W().z(),
                                                              cfg.table_clearance_m)};
  // Where a pair's centre may lie for some orientation to pass the filters: the Reference points
  // sit t ahead of the centre (box) and d - t behind it (height) along the approach, so a centre
  // may lie up to t outside the box and up to d - t below the height limit. Exact for
  // ContactCentre; the orientations are filtered exactly in step 3.
  const bool reference_points = cfg.filter_points == GraspFilterPoints::Reference;
  const double box_slack = reference_points ? gripper.fingertip_past_centre_m : 0.0;
  const double height_slack =
      reference_points ? gripper.finger_depth_m - gripper.fingertip_past_centre_m : 0.0;
  const Aabb centre_box_W = target_box_W.inflated(Eigen::Vector3d::Constant(box_slack));
  const double min_centre_z = filters.min_z_W - height_slack;
  Detail local;
  Detail& d = detail ? *detail : local;
  d = Detail{};

  // Voxel blocks: C may hold a grasp centre (the centre box), L a label (C grown by the label
  // radius), F the smoothing (L grown by its radius, zeros there), M the mask's surface voxels.
  const Eigen::Vector3i box_lo = tsdf.worldToVoxel(centre_box_W.min_m);
  const Eigen::Vector3i box_hi = tsdf.worldToVoxel(centre_box_W.max_m);
  if ((box_hi.array() < 0).any() || (box_lo.array() > r - 1).any() ||
      (box_lo.array() > box_hi.array()).any())
    return {};
  const Block centre_block{box_lo.cwiseMax(0), box_hi.cwiseMin(r - 1)};
  const Block label_block = centre_block.grown(cfg.label_radius_vox, r);
  const Block filter_block = label_block.grown(static_cast<int>(4.0 * cfg.smoothing_sigma_vox + 0.5), r);
  const int mask_radius = static_cast<int>(std::ceil(cfg.mask_distance_m / voxel - 1e-9));
  const Block mask_block = label_block.grown(mask_radius, r);

  // 1. Contacts near the centre box: a centre inside it lies at most max_width / 2 from them.
  const Aabb contact_region = centre_box_W.inflated(Eigen::Vector3d::Constant(0.5 * max_width + voxel));
  const Block scan_block = Block{tsdf.worldToVoxel(contact_region.min_m).cwiseMax(0),
                                 tsdf.worldToVoxel(contact_region.max_m).cwiseMin(r - 1)}
                               .grown(0, r);
  struct Contact {
    Eigen::Vector3d p, n;
  };
  std::vector<Contact> contacts;
  // Normals are needed at contacts and at their opposite points, within max_width of them.
  DetectBuffers& buf = detectBuffers();
  NormalField normals(grid, scan_block.grown(static_cast<int>(std::ceil(max_width / voxel)) + 1, r),
                      buf.gradient, buf.state);
  std::vector<std::uint8_t>& near_surface = buf.near_surface;
  near_surface.assign(mask_block.size(), 0);
  const auto markSurface = [&](int i, int j, int k) {
    if (mask_block.contains(i, j, k)) near_surface[mask_block.index(i, j, k)] = 1;
  };
  std::size_t crossing = 0;
  const Eigen::Vector3i scan_lo = scan_block.lo.cwiseMin(mask_block.lo);
  const Eigen::Vector3i scan_hi = scan_block.hi.cwiseMax(mask_block.hi);
  for (int i = scan_lo.x(); i <= scan_hi.x(); ++i)
    for (int j = scan_lo.y(); j <= scan_hi.y(); ++j)
      for (int k = scan_lo.z(); k <= scan_hi.z(); ++k) {
        const std::size_t n0 = grid.index(i, j, k);
        if (!grid.observed(n0)) continue;
        const float f0 = grid.tsdf(n0);
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3i q(i, j, k);
          q[a] += 1;
          if (q[a] >= r) continue;
          const std::size_t n1 = grid.index(q.x(), q.y(), q.z());
          if (!grid.observed(n1)) continue;
          const float f1 = grid.tsdf(n1);
          if ((f0 < 0.0f) == (f1 < 0.0f)) continue;
          markSurface(i, j, k);
          markSurface(q.x(), q.y(), q.z());
          const double t = double(f0) / (double(f0) - double(f1));
          const Eigen::Vector3d p = grid.centre(i, j, k) + t * voxel * Eigen::Vector3d::Unit(a);
          if (!contact_region.contains(p)) continue;
          if (crossing++ % static_cast<std::size_t>(cfg.surface_stride) != 0) continue;
          Eigen::Vector3d n;
          if (normals.normal(p, &n)) contacts.push_back({p, n});
        }
      }
  d.contacts = contacts.size();

  // The target's observed surface; a contact is on it if a target voxel lies within one voxel
  // of the point half a voxel inside the contact.
  const std::vector<std::uint8_t> target =
      cfg.target_contacts_only ? segmentTarget(tsdf, target_box_W, cfg.target_segmentation)
                               : std::vector<std::uint8_t>{};
  const auto onTarget = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (!cfg.target_contacts_only) return true;
    const Eigen::Vector3i v = tsdf.worldToVoxel(p - 0.5 * voxel * n);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const Eigen::Vector3i q = v + Eigen::Vector3i(di, dj, dk);
          if (tsdf.inBounds(q.x(), q.y(), q.z()) && target[tsdf.index(q.x(), q.y(), q.z())]) return true;
        }
    return false;
  };

  // 2. Antipodal pairs: march from p1 along -n1 to where the TSDF turns positive.
  const double step = 0.5 * voxel;
  const double support_spacing = cfg.support_spacing_vox * voxel;
  std::vector<Pair> pairs;
  for (const Contact& c1 : contacts) {
    const double first = exitDistance(grid, c1.p, -c1.n, 0.5 * voxel, max_width, step);
    if (first < cfg.min_width_m) continue;
    const Eigen::Vector3d p2_first = c1.p - first * c1.n;
    Eigen::Vector3d n2_first;
    if (!normals.normal(p2_first, &n2_first)) continue;
    // Closing axis: the bisector of both inward contact normals, so that the symmetric tilt a
    // projective TSDF gives normals near a box's edges or a can's rim cancels; both contacts
    // are found again along it from the middle, twice (the first pair is lopsided where the
    // normal at p1 is tilted).
    Eigen::Vector3d p1 = c1.p, p2 = p2_first, n1 = c1.n, n2 = n2_first, y;
    double width = first;
    bool ok = true;
    for (int refine = 0; refine < 2 && ok; ++refine) {
      const Eigen::Vector3d bisector = n2 - n1;
      ok = bisector.norm() > 1e-6;
      if (!ok) break;
      y = bisector.normalized();
      const Eigen::Vector3d mid = 0.5 * (p1 + p2);
      const double s1 = exitDistance(grid, mid, -y, 0.0, max_width, step);
      const double s2 = exitDistance(grid, mid, y, 0.0, max_width, step);
      ok = s1 >= 0.0 && s2 >= 0.0;
      if (!ok) break;
      width = s1 + s2;
      p1 = mid - s1 * y;
      p2 = mid + s2 * y;
      ok = normals.normal(p1, &n1) && normals.normal(p2, &n2);
    }
    if (!ok || width < cfg.min_width_m || width > max_width) continue;
    const Eigen::Vector3d centre = 0.5 * (p1 + p2);
    if (!centre_box_W.contains(centre) || !(centre.z() > min_centre_z)) continue;
    if (!onTarget(p1, n1) || !onTarget(p2, n2)) continue;  // would close on a neighbour
    const double angle1 = std::acos(std::clamp(-n1.dot(y), -1.0, 1.0));
    const double angle2 = std::acos(std::clamp(n2.dot(y), -1.0, 1.0));
    if (angle1 > cone_rad || angle2 > cone_rad) continue;
    const double antipodality = (1.0 - std::pow(angle1 / cone_rad, 2)) * (1.0 - std::pow(angle2 / cone_rad, 2));
    const double support =
        contactSupport(grid, p1, n1, support_spacing, cfg.unobserved_surface_credit) *
        contactSupport(grid, p2, n2, support_spacing, cfg.unobserved_surface_credit);
    const double bound = antipodality * support;
    if (bound > 0.0) pairs.push_back({centre, y, width, bound});
  }
  d.pairs = pairs.size();
  // Best first, so that most later pairs are dominated and skipped (stable: deterministic).
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& a, const Pair& b) { return a.bound > b.bound; });

  // Gripper body samples in G (fingers first: they collide most often). Within each box they are
  // visited in a strided order, so a body that touches something is found after a few samples
  // spread over the box rather than after a sweep through its neighbouring ones; whether a body
  // collides does not depend on the order.
  std::vector<Eigen::Vector3d> body_G;
  {
    const double spacing = cfg.body_sample_spacing_vox * voxel;
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    for (const OrientedBox& b : gripperBoxes(I, gripper)) {
      std::vector<Eigen::Vector3d> box;
      addBoxHull(b.T_W_B.translation(), b.half_extents_m, spacing, &box);
      constexpr std::size_t kStride = 7;
      for (std::size_t first = 0; first < kStride; ++first)
        for (std::size_t i = first; i < box.size(); i += kStride) body_G.push_back(box[i]);
    }
  }
  const double inv_voxel = 1.0 / voxel;
  // Whether the body at R_W_G, centre touches an occupied or an unobserved voxel.
  const auto bodyCollides = [&](const Eigen::Matrix3d& R_W_G, const Eigen::Vector3d& centre) {
    const Eigen::Matrix3d A = R_W_G * inv_voxel;
    const Eigen::Vector3d b = grid.toGrid(centre);
    for (const Eigen::Vector3d& s : body_G) {
      const Grid::Cell cell = grid.nearestCell(A * s + b);
      if (cell == Grid::Cell::kUnknown) return true;
      if (cell == Grid::Cell::kOccupied) {
        // Confirm sub-voxel: the nearest voxel is coarse next to a tight face (a 7 cm box in
        // an 8 cm opening leaves 5 mm per finger).
        double observed = 0.0;
        if (grid.sample<false>(R_W_G * s + centre, &observed) < 0.0) return true;
      }
    }
    return false;
  };

  // 3-5. Orientations, collision checks and the raw quality volumes, one per approach sector.
  const std::size_t voxels = filter_block.size();
  const int sectors = cfg.approach_sectors;
  const int channels = sectors > 1 ? sectors + 1 : 1;  // + one for near-vertical approaches
  const auto channelOf = [&](const Eigen::Vector3d& z) {
    if (sectors <= 1) return 0;
    if (std::abs(z.z()) > kSteepApproachZ) return sectors;
    const double turns = (std::atan2(z.y(), z.x()) + std::numbers::pi) / (2.0 * std::numbers::pi);
    return static_cast<int>(std::floor(turns * sectors + 0.5)) % sectors;
  };
  // Per channel (buffers reused; a channel's volumes are filled when its first grasp arrives).
  std::vector<std::vector<float>>& raw = buf.raw;
  std::vector<std::vector<int>>& label = buf.label;
  std::vector<bool>& used = buf.raw_used;
  if (raw.size() < static_cast<std::size_t>(channels)) {
    raw.resize(static_cast<std::size_t>(channels));
    label.resize(static_cast<std::size_t>(channels));
  }
  used.assign(static_cast<std::size_t>(channels), false);
  // Per channel, the index box of the label cubes written (raw is 0 and label -1 outside it).
  std::vector<Block> written(static_cast<std::size_t>(channels),
                             Block{Eigen::Vector3i::Constant(r), Eigen::Vector3i::Constant(-1)});
  std::vector<Candidate> candidates;
  const int lr = cfg.label_radius_vox;
  struct Approach {
    double abs_z;
    int channel;
    Eigen::Vector3d z;
  };
  std::vector<Approach> approaches;
  std::vector<double> best_q(static_cast<std::size_t>(channels));
  std::vector<Eigen::Matrix3d> best_R(static_cast<std::size_t>(channels));
  for (const Pair& pair : pairs) {
    const Eigen::Vector3i cv = tsdf.worldToVoxel(pair.centre_W);
    if (!centre_block.contains(cv.x(), cv.y(), cv.z())) continue;
    const int i0 = std::max(0, cv.x() - lr), i1 = std::min(r - 1, cv.x() + lr);
    const int j0 = std::max(0, cv.y() - lr), j1 = std::min(r - 1, cv.y() + lr);
    const int k0 = std::max(0, cv.z() - lr), k1 = std::min(r - 1, cv.z() + lr);
    // Whether this pair could still raise some voxel of a channel's volume.
    const auto canRaise = [&](int c) {
      if (!used[static_cast<std::size_t>(c)]) return true;
      const std::vector<float>& v = raw[static_cast<std::size_t>(c)];
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j)
          for (int k = k0; k <= k1; ++k)
            if (static_cast<float>(pair.bound) > v[filter_block.index(i, j, k)]) return true;
      return false;
    };

    const Eigen::Vector3d& y = pair.closing_W;
    Eigen::Vector3d z0 = -Eigen::Vector3d::UnitZ() + y.z() * y;  // straight down, made normal to y
    if (z0.norm() < 1e-6) z0 = Eigen::Vector3d::UnitX() - y.x() * y;
    z0.normalize();
    const Eigen::Vector3d x0 = y.cross(z0);
    approaches.clear();
    std::vector<int> raisable(static_cast<std::size_t>(channels), -1);  // -1 unknown, 0, 1
    for (int k = 0; k < cfg.approach_count; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / cfg.approach_count;
      const Eigen::Vector3d z = std::cos(phi) * z0 + std::sin(phi) * x0;
      // Per orientation: the filtered points move with the approach.
      Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
      T_W_G.linear() << y.cross(z), y, z;
      T_W_G.translation() = pair.centre_W;
      if (!graspAdmissible(T_W_G, target_box_W, filters)) continue;
      const int c = channelOf(z);
      int& ok = raisable[static_cast<std::size_t>(c)];
      if (ok < 0) ok = canRaise(c) ? 1 : 0;
      if (ok) approaches.push_back({std::abs(z.z()), c, z});
    }
    if (approaches.empty()) continue;  // dominated everywhere
    ++d.pairs_evaluated;
    // Most horizontal first: among equally good approaches of a sector it wins.
    std::stable_sort(approaches.begin(), approaches.end(),
                     [](const Approach& a, const Approach& b) { return a.abs_z < b.abs_z; });
    std::fill(best_q.begin(), best_q.end(), 0.0);
    for (const Approach& ap : approaches) {
      const auto c = static_cast<std::size_t>(ap.channel);
      if (best_q[c] >= pair.bound) continue;  // this sector already has a free body
      Eigen::Matrix3d R;
      R.col(0) = y.cross(ap.z);
      R.col(1) = y;
      R.col(2) = ap.z;
      if (bodyCollides(R, pair.centre_W)) continue;
      best_q[c] = pair.bound;
      best_R[c] = R;
    }
    for (std::size_t c = 0; c < best_q.size(); ++c) {
      if (!(best_q[c] > 0.0)) continue;
      const int id = static_cast<int>(candidates.size());
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = best_R[c];
      T.translation() = pair.centre_W;
      candidates.push_back({T, best_q[c], pair.width_m});
      if (!used[c]) {
        used[c] = true;
        raw[c].assign(voxels, 0.0f);
        label[c].assign(voxels, -1);
      }
      const auto q = static_cast<float>(best_q[c]);
      written[c].lo = written[c].lo.cwiseMin(Eigen::Vector3i(i0, j0, k0));
      written[c].hi = written[c].hi.cwiseMax(Eigen::Vector3i(i1, j1, k1));
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j)
          for (int k = k0; k <= k1; ++k) {
            const std::size_t n = filter_block.index(i, j, k);
            if (q > raw[c][n]) {
              raw[c][n] = q;
              label[c][n] = id;
            }
          }
    }
  }
  d.candidates = candidates.size();

  // VGN's post-processing per sector: smooth, mask, threshold, non-maximum suppression.
  dilateCubeLinear(near_surface, mask_block.dims(), mask_radius);
  std::vector<std::uint8_t>& valid = buf.valid;  // near an observed surface, on the filter block
  valid.assign(voxels, 0);
  for (int i = label_block.lo.x(); i <= label_block.hi.x(); ++i)
    for (int j = label_block.lo.y(); j <= label_block.hi.y(); ++j)
      for (int k = label_block.lo.z(); k <= label_block.hi.z(); ++k)
        valid[filter_block.index(i, j, k)] = near_surface[mask_block.index(i, j, k)];
  if (detail) {
    d.raw_quality.assign(tsdf.voxelCount(), 0.0f);
    d.quality.assign(tsdf.voxelCount(), 0.0f);
  }
  const auto threshold = static_cast<float>(cfg.quality_threshold);
  // Each channel is filtered on the sub-block of the filter block around its written cubes,
  // grown by the filters' reach (clipped to the filter block): outside the written cubes raw is
  // 0, so every line of the sub-block sees at its ends either the filter block's own border or
  // zeros that continue beyond it, and the separable filters (edge mode "nearest") give every
  // voxel of the sub-block the same value as on the whole filter block; outside it the smoothed
  // quality is 0 (no label) and nothing is selected.
  const int reach = std::max(static_cast<int>(4.0 * cfg.smoothing_sigma_vox + 0.5), cfg.nms_size_vox);
  std::vector<Grasp> grasps;
  std::vector<int> emitted(candidates.size(), -1);  // candidate -> index in grasps
  std::vector<float> quality;
  for (std::size_t c = 0; c < used.size(); ++c) {
    if (!used[c]) continue;
    const Block sub{(written[c].lo.array() - reach).max(filter_block.lo.array()).matrix(),
                    (written[c].hi.array() + reach).min(filter_block.hi.array()).matrix()};
    const auto sdims = sub.dims();
    quality.resize(sub.size());
    for (int i = sub.lo.x(); i <= sub.hi.x(); ++i)
      for (int j = sub.lo.y(); j <= sub.hi.y(); ++j)
        for (int k = sub.lo.z(); k <= sub.hi.z(); ++k)
          quality[sub.index(i, j, k)] = raw[c][filter_block.index(i, j, k)];
    gaussianSmooth(quality, sdims, cfg.smoothing_sigma_vox);
    for (int i = sub.lo.x(); i <= sub.hi.x(); ++i)
      for (int j = sub.lo.y(); j <= sub.hi.y(); ++j)
        for (int k = sub.lo.z(); k <= sub.hi.z(); ++k) {
          const std::size_t n = filter_block.index(i, j, k);
          float& q = quality[sub.index(i, j, k)];
          if (label[c][n] < 0 || !valid[n]) q = 0.0f;
          if (detail) {
            const std::size_t m = grid.index(i, j, k);
            d.raw_quality[m] = std::max(d.raw_quality[m], raw[c][n]);
            d.quality[m] = std::max(d.quality[m], q);
          }
        }
    for (float& q : quality)
      if (q < threshold) q = 0.0f;
    const std::vector<float> local_max = maximumFilter(quality, sdims, cfg.nms_size_vox);
    for (int i = sub.lo.x(); i <= sub.hi.x(); ++i)
      for (int j = sub.lo.y(); j <= sub.hi.y(); ++j)
        for (int k = sub.lo.z(); k <= sub.hi.z(); ++k) {
          const std::size_t s_n = sub.index(i, j, k);
          if (!(quality[s_n] > 0.0f) || quality[s_n] != local_max[s_n]) continue;
          const std::size_t n = filter_block.index(i, j, k);
          const auto id = static_cast<std::size_t>(label[c][n]);
          Grasp g;
          g.T_W_G = candidates[id].T_W_G;
          g.quality = quality[s_n];
          g.width_m = candidates[id].width_m;
          g.voxel = Eigen::Vector3i(i, j, k);
          if (emitted[id] < 0) {
            emitted[id] = static_cast<int>(grasps.size());
            grasps.push_back(g);
          } else if (g.quality > grasps[static_cast<std::size_t>(emitted[id])].quality) {
            grasps[static_cast<std::size_t>(emitted[id])] = g;  // one grasp per candidate
          }
        }
  }
  const auto before = grasps.size();
  std::erase_if(grasps, [&](const Grasp& g) { return penetratesOccupied(grid, g.T_W_G, gripper); });
  d.rejected_exact = before - grasps.size();
  std::stable_sort(grasps.begin(), grasps.end(), [&](const Grasp& a, const Grasp& b) {
    if (a.quality != b.quality) return a.quality > b.quality;
    return grid.index(a.voxel.x(), a.voxel.y(), a.voxel.z()) <
           grid.index(b.voxel.x(), b.voxel.y(), b.voxel.z());
  });
  return grasps;
}

}  // namespace apm::core
