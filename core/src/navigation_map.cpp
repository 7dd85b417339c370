#include "apm/core/navigation_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace apm::core {

int NavigationMapConfig::cellsXY() const {
  return static_cast<int>(std::lround(size_m / cell_m));
}
int NavigationMapConfig::cellsZ() const {
  return static_cast<int>(std::lround((max_z_m - min_z_m) / voxel_z_m));
}

std::string NavigationMapConfig::validate() const {
  std::ostringstream err;
  const auto finite = [](double x) { return std::isfinite(x); };
  if (!(size_m > 0.0) || !finite(size_m)) err << "size_m must be positive; ";
  if (!(cell_m > 0.0) || !finite(cell_m)) err << "cell_m must be positive; ";
  if (!centre_W.allFinite()) err << "centre_W must be finite; ";
  if (!finite(min_z_m) || !finite(max_z_m) || !(max_z_m > min_z_m))
    err << "max_z_m must exceed min_z_m; ";
  if (!(voxel_z_m > 0.0) || !finite(voxel_z_m)) err << "voxel_z_m must be positive; ";
  if (err.str().empty()) {
    if (cellsXY() < 1 || cellsXY() > 4096) err << "size_m / cell_m must be in [1, 4096]; ";
    if (cellsZ() < 1 || cellsZ() > 1024) err << "(max_z_m - min_z_m) / voxel_z_m must be in [1, 1024]; ";
    if (double(cellsXY()) * cellsXY() * cellsZ() > 2e8)
      err << "size_m, cell_m, voxel_z_m: more than 2e8 voxels; ";
  }
  if (!finite(floor_max_z_m)) err << "floor_max_z_m must be finite; ";
  if (!finite(min_obstacle_z_m) || !finite(max_obstacle_z_m) || !(max_obstacle_z_m > min_obstacle_z_m))
    err << "max_obstacle_z_m must exceed min_obstacle_z_m; ";
  if (!(max_range_m > 0.0) || !finite(max_range_m)) err << "max_range_m must be positive; ";
  if (pixel_stride < 1 || pixel_stride > 64) err << "pixel_stride must be in [1, 64]; ";
  if (!(surface_fill_max_gap_m >= 0.0) || !finite(surface_fill_max_gap_m))
    err << "surface_fill_max_gap_m must be >= 0; ";
  if (!(log_odds_hit > 0.0f)) err << "log_odds_hit must be positive; ";
  if (!(log_odds_miss < 0.0f)) err << "log_odds_miss must be negative; ";
  if (!(log_odds_min < 0.0f) || !std::isfinite(log_odds_min)) err << "log_odds_min must be negative; ";
  if (!(log_odds_max > 0.0f) || !std::isfinite(log_odds_max)) err << "log_odds_max must be positive; ";
  if (!(occupied_log_odds >= log_odds_min && occupied_log_odds < log_odds_max))
    err << "occupied_log_odds must lie in [log_odds_min, log_odds_max); ";
  if (!(free_log_odds > log_odds_min && free_log_odds <= occupied_log_odds))
    err << "free_log_odds must lie in (log_odds_min, occupied_log_odds]; ";
  return err.str();
}

NavigationMap::NavigationMap(const Config& config) : config_(config) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("NavigationMap::Config: " + err);
  nxy_ = config_.cellsXY();
  nz_ = config_.cellsZ();
  origin_W_ = gridOrigin_W();
  const std::size_t n = static_cast<std::size_t>(nxy_) * static_cast<std::size_t>(nxy_) *
                        static_cast<std::size_t>(nz_);
  log_odds_.assign(n, 0.0f);
  mark_.assign(n, 0);
  floor_seen_.assign(static_cast<std::size_t>(nxy_) * static_cast<std::size_t>(nxy_), 0);
}

Eigen::Vector3d NavigationMap::gridOrigin_W() const {
  const double half = 0.5 * config_.cellsXY() * config_.cell_m;
  return {config_.centre_W.x() - half, config_.centre_W.y() - half, config_.min_z_m};
}

void NavigationMap::reset() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  std::fill(floor_seen_.begin(), floor_seen_.end(), std::uint8_t{0});
}

template <class Visit>
void NavigationMap::walkVoxels(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
                               Visit&& visit) const {
  // Grid coordinates: voxel (ix, iy, iz) covers [ix, ix + 1) x [iy, iy + 1) x [iz, iz + 1).
  const Eigen::Vector3d scale(config_.cell_m, config_.cell_m, config_.voxel_z_m);
  const Eigen::Vector3d g0 = (from_W - origin_W_).cwiseQuotient(scale);
  const Eigen::Vector3d g1 = (to_W - origin_W_).cwiseQuotient(scale);
  const Eigen::Vector3d dir = g1 - g0;
  const Eigen::Vector3i n(nxy_, nxy_, nz_);
  double t_enter = 0.0, t_exit = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.0) {
      if (g0[a] < 0.0 || g0[a] >= n[a]) return;
      continue;
    }
    double ta = (0.0 - g0[a]) / dir[a], tb = (n[a] - g0[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t_enter = std::max(t_enter, ta);
    t_exit = std::min(t_exit, tb);
  }
  if (t_enter > t_exit) return;
  const Eigen::Vector3d p = g0 + t_enter * dir;
  Eigen::Vector3i v;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    v[a] = std::clamp(static_cast<int>(std::floor(p[a])), 0, n[a] - 1);
    if (dir[a] > 0.0) {
      step[a] = 1;
      t_delta[a] = 1.0 / dir[a];
      t_max[a] = t_enter + (v[a] + 1 - p[a]) / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      t_delta[a] = -1.0 / dir[a];
      t_max[a] = t_enter + (v[a] - p[a]) / dir[a];
    } else {
      step[a] = 0;
      t_delta[a] = std::numeric_limits<double>::infinity();
      t_max[a] = std::numeric_limits<double>::infinity();
    }
  }
  // The end voxel, if the segment ends inside the grid.
  bool end_inside = t_exit >= 1.0;
  Eigen::Vector3i e(-1, -1, -1);
  if (end_inside) {
    for (int a = 0; a < 3; ++a) {
      e[a] = static_cast<int>(std::floor(g1[a]));
      if (e[a] < 0 || e[a] >= n[a]) end_inside = false;
    }
  }
  const int max_steps = n.sum() + 3;
  for (int s = 0; s < max_steps; ++s) {
    if (end_inside && v == e) {
      visit(v, true);
      return;
    }
    visit(v, false);
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > t_exit) return;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= n[a]) return;
    t_max[a] += t_delta[a];
  }
}

void NavigationMap::touch(const Eigen::Vector3i& c, std::uint8_t m) {
  const std::size_t idx = index(c.x(), c.y(), c.z());
  if (mark_[idx] == 0) touched_.push_back(static_cast<std::uint32_t>(idx));
  mark_[idx] = std::max(mark_[idx], m);
}

void NavigationMap::traceRay(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
                             bool end_is_hit) {
  walkVoxels(from_W, to_W, [&](const Eigen::Vector3i& v, bool is_end) {
    if (!is_end)
      touch(v, 1);
    else if (end_is_hit)
      touch(v, 2);
  });
}

void NavigationMap::integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                              const Eigen::Isometry3d& T_W_C) {
  if (const std::string err = intrinsics.validate(); !err.empty())
    throw std::invalid_argument("NavigationMap::integrate: intrinsics: " + err);
  if (depth.width_px != intrinsics.width_px || depth.height_px != intrinsics.height_px ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width_px) *
                                  static_cast<std::size_t>(depth.height_px))
    throw std::invalid_argument("NavigationMap::integrate: depth image size does not match intrinsics");
  if (!T_W_C.matrix().allFinite())
    throw std::invalid_argument("NavigationMap::integrate: T_W_C must be finite");
  const Eigen::Vector3d o = T_W_C.translation();
  const Eigen::Matrix3d R = T_W_C.linear();
  const int stride = config_.pixel_stride;
  touched_.clear();
  const int cols = (depth.width_px + stride - 1) / stride;
  const int rows = (depth.height_px + stride - 1) / stride;
  const bool fill = config_.surface_fill_max_gap_m > 0.0;
  // Obstacle end points per sampled pixel (NaN where the ray did not end on an obstacle).
  if (fill)
    ends_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows),
                 Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  for (int v = 0; v < depth.height_px; v += stride) {
    for (int u = 0; u < depth.width_px; u += stride) {
      const double d = depth.at(u, v);
      if (!(d > 0.0) || !std::isfinite(d)) continue;
      const Eigen::Vector3d ray_W = R * intrinsics.pixelRay(u, v);
      const double length = d * ray_W.norm();
      if (length > config_.max_range_m) {
        traceRay(o, o + ray_W * (config_.max_range_m / ray_W.norm()), false);
        continue;
      }
      const Eigen::Vector3d p = o + d * ray_W;
      if (p.z() < config_.floor_max_z_m) {
        const Eigen::Vector2d g = (p.head<2>() - origin_W_.head<2>()) / config_.cell_m;
        const int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
        if (ix >= 0 && iy >= 0 && ix < nxy_ && iy < nxy_)
          floor_seen_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nxy_) +
                      static_cast<std::size_t>(ix)] = 1;
        traceRay(o, p, false);
        // The floor point's own voxel was marked as traversed only if the ray left it before p;
        // traceRay stops at the end voxel, so it is never cleared by its own floor hit.
      } else {
        traceRay(o, p, true);
        if (fill)
          ends_[static_cast<std::size_t>(v / stride) * static_cast<std::size_t>(cols) +
                static_cast<std::size_t>(u / stride)] = p.cast<float>();
      }
    }
  }
  if (fill) {
    // Surface fill: neighbouring samples on the same surface (end points closer than the gap)
    // also mark the voxels between them as hits, so a surface seen at a grazing angle (a table
    // top from across the room) has no holes between the sparse ray end points.
    const double gap2 = config_.surface_fill_max_gap_m * config_.surface_fill_max_gap_m;
    const auto hitLine = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
      if (!a.allFinite() || !b.allFinite() || (a - b).cast<double>().squaredNorm() > gap2) return;
      walkVoxels(a.cast<double>(), b.cast<double>(),
                 [&](const Eigen::Vector3i& c, bool) { touch(c, 2); });
    };
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const Eigen::Vector3f& a = ends_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
        if (!a.allFinite()) continue;
        if (c + 1 < cols) hitLine(a, ends_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c + 1)]);
        if (r + 1 < rows) hitLine(a, ends_[static_cast<std::size_t>(r + 1) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)]);
      }
  }
  for (const std::uint32_t idx : touched_) {
    float& l = log_odds_[idx];
    l = std::clamp(l + (mark_[idx] == 2 ? config_.log_odds_hit : config_.log_odds_miss),
                   config_.log_odds_min, config_.log_odds_max);
    mark_[idx] = 0;
  }
  touched_.clear();
}

void NavigationMap::markFree(const Eigen::Vector2d& centre_W, double radius_m) {
  const double r2 = radius_m * radius_m;
  for (int iy = 0; iy < nxy_; ++iy) {
    for (int ix = 0; ix < nxy_; ++ix) {
      const Eigen::Vector2d c =
          origin_W_.head<2>() + config_.cell_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      if ((c - centre_W).squaredNorm() > r2) continue;
      floor_seen_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nxy_) +
                  static_cast<std::size_t>(ix)] = 1;
      for (int iz = 0; iz < nz_; ++iz) {
        const double zc = origin_W_.z() + (iz + 0.5) * config_.voxel_z_m;
        if (zc >= config_.min_obstacle_z_m && zc <= config_.max_obstacle_z_m)
          log_odds_[index(ix, iy, iz)] = config_.log_odds_min;
      }
    }
  }
}

OccupancyGrid NavigationMap::grid() const {
  OccupancyGrid out(nxy_, nxy_, config_.cell_m, origin_W_.head<2>());
  int iz_lo = nz_, iz_hi = -1;
  for (int iz = 0; iz < nz_; ++iz) {
    const double zc = origin_W_.z() + (iz + 0.5) * config_.voxel_z_m;
    if (zc >= config_.min_obstacle_z_m && zc <= config_.max_obstacle_z_m) {
      iz_lo = std::min(iz_lo, iz);
      iz_hi = std::max(iz_hi, iz);
    }
  }
  for (int iy = 0; iy < nxy_; ++iy) {
    for (int ix = 0; ix < nxy_; ++ix) {
      bool occupied = false, all_free = iz_lo <= iz_hi;
      for (int iz = iz_lo; iz <= iz_hi; ++iz) {
        const float l = log_odds_[index(ix, iy, iz)];
        if (l > config_.occupied_log_odds) {
          occupied = true;
          break;
        }
        if (!(l < config_.free_log_odds)) all_free = false;
      }
      CellState s = CellState::Unknown;
      if (occupied)
        s = CellState::Occupied;
      else if (floorSeen(ix, iy) || all_free)
        s = CellState::Free;
      out.set(ix, iy, s);
    }
  }
  return out;
}

}  // namespace apm::core
