#include "apm/core/support_plane.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apm::core {

std::string SupportPlaneConfig::validate() const {
  std::string err;
  if (!(search_below_m >= 0.0) || !std::isfinite(search_below_m)) err += "search_below_m ";
  if (!(search_above_m >= 0.0) || !std::isfinite(search_above_m)) err += "search_above_m ";
  if (!(search_below_m + search_above_m > 0.0)) err += "search band empty ";
  if (!(height_bin_m > 0.0) || !std::isfinite(height_bin_m)) err += "height_bin_m ";
  if (!(plane_tolerance_m >= 0.0) || !std::isfinite(plane_tolerance_m)) err += "plane_tolerance_m ";
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) err += "cell_m ";
  if (!(grid_half_size_m > 0.0) || !(grid_half_size_m / cell_m <= 2000.0)) err += "grid_half_size_m ";
  if (min_cell_points < 1) err += "min_cell_points ";
  if (min_plane_points < 1) err += "min_plane_points ";
  if (pixel_stride < 1) err += "pixel_stride ";
  return err;
}

SupportPlaneEstimator::SupportPlaneEstimator(const Aabb& rough_target_W, const Config& config)
    : config_(config), target_xy_(rough_target_W.center().head<2>()) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("SupportPlaneConfig: " + err);
  band_lo_m_ = rough_target_W.min_m.z() - config_.search_below_m;
  bins_ = std::max(1, static_cast<int>(std::ceil((config_.search_below_m + config_.search_above_m) /
                                                 config_.height_bin_m)));
  cells_ = static_cast<int>(std::ceil(2.0 * config_.grid_half_size_m / config_.cell_m));
  reset();
}

void SupportPlaneEstimator::reset() {
  bin_count_.assign(static_cast<std::size_t>(bins_), 0);
  bin_sum_m_.assign(static_cast<std::size_t>(bins_), 0.0);
  cell_bin_count_.assign(static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_) *
                             static_cast<std::size_t>(bins_),
                         0);
}

int SupportPlaneEstimator::cellIndex(const Eigen::Vector2d& p_W) const {
  const Eigen::Vector2d g = (p_W - target_xy_) / config_.cell_m + Eigen::Vector2d::Constant(0.5 * cells_);
  const int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
  if (ix < 0 || iy < 0 || ix >= cells_ || iy >= cells_) return -1;
  return iy * cells_ + ix;
}

void SupportPlaneEstimator::integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                                      const Eigen::Isometry3d& T_W_C) {
  const int s = config_.pixel_stride;
  for (int v = 0; v < depth.height_px; v += s)
    for (int u = 0; u < depth.width_px; u += s) {
      const double d = depth.at(u, v);
      if (!(d > 0.0)) continue;
      const Eigen::Vector3d p = T_W_C * (d * intrinsics.pixelRay(u, v));
      const int bin = static_cast<int>(std::floor((p.z() - band_lo_m_) / config_.height_bin_m));
      if (bin < 0 || bin >= bins_) continue;
      const auto b = static_cast<std::size_t>(bin);
      ++bin_count_[b];
      bin_sum_m_[b] += p.z();
      const int cell = cellIndex(p.head<2>());
      if (cell < 0) continue;
      std::uint16_t& c = cell_bin_count_[static_cast<std::size_t>(cell) * static_cast<std::size_t>(bins_) + b];
      if (c < UINT16_MAX) ++c;
    }
}

std::vector<std::uint8_t> SupportPlaneEstimator::connectedTableCells(int best_bin) const {
  const int reach = static_cast<int>(std::floor(config_.plane_tolerance_m / config_.height_bin_m));
  const int b0 = std::max(0, best_bin - reach), b1 = std::min(bins_ - 1, best_bin + reach);
  const auto n = static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_);
  std::vector<std::uint8_t> table(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    int count = 0;
    for (int b = b0; b <= b1; ++b) count += cell_bin_count_[c * static_cast<std::size_t>(bins_) + static_cast<std::size_t>(b)];
    table[c] = count >= config_.min_cell_points ? 1 : 0;
  }
  // Flood fill from the table cell nearest the target (the target stands on it and hides the
  // cell right under itself).
  const int centre = cellIndex(target_xy_);
  int seed = -1;
  double seed_d = 1e300;
  for (int c = 0; c < static_cast<int>(n); ++c) {
    if (!table[static_cast<std::size_t>(c)]) continue;
    const double d = std::hypot(c % cells_ - centre % cells_, c / cells_ - centre / cells_);
    if (d < seed_d) {
      seed_d = d;
      seed = c;
    }
  }
  std::vector<std::uint8_t> connected(n, 0);
  if (seed < 0) return connected;
  std::vector<int> stack{seed};
  connected[static_cast<std::size_t>(seed)] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int cx = c % cells_, cy = c / cells_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= cells_ || y >= cells_) continue;
        const auto m = static_cast<std::size_t>(y * cells_ + x);
        if (!table[m] || connected[m]) continue;
        connected[m] = 1;
        stack.push_back(static_cast<int>(m));
      }
  }
  return connected;
}

std::optional<SupportPlane> SupportPlaneEstimator::estimate() const {
  const auto best = std::max_element(bin_count_.begin(), bin_count_.end());  // first on ties
  if (best == bin_count_.end() || *best < config_.min_plane_points) return std::nullopt;
  const int best_bin = static_cast<int>(best - bin_count_.begin());
  SupportPlane plane;
  plane.points = *best;
  plane.height_m = bin_sum_m_[static_cast<std::size_t>(best_bin)] / *best;
  const std::vector<std::uint8_t> table = connectedTableCells(best_bin);
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(cells_), hi = Eigen::Vector2i::Constant(-1);
  for (int c = 0; c < cells_ * cells_; ++c)
    if (table[static_cast<std::size_t>(c)]) {
      lo = lo.cwiseMin(Eigen::Vector2i(c % cells_, c / cells_));
      hi = hi.cwiseMax(Eigen::Vector2i(c % cells_, c / cells_));
    }
  if (hi.x() < 0) return std::nullopt;
  const Eigen::Vector2d grid_lo = target_xy_ - Eigen::Vector2d::Constant(0.5 * cells_ * config_.cell_m);
  plane.min_xy_m = grid_lo + config_.cell_m * lo.cast<double>();
  plane.max_xy_m = grid_lo + config_.cell_m * (hi + Eigen::Vector2i::Ones()).cast<double>();
  return plane;
}

}  // namespace apm::core
