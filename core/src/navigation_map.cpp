#include "apm/core/navigation_map.hpp"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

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
  scale_ = Eigen::Vector3d(config_.cell_m, config_.cell_m, config_.voxel_z_m);
  const std::size_t n = static_cast<std::size_t>(nxy_) * static_cast<std::size_t>(nxy_) *
                        static_cast<std::size_t>(nz_);
  log_odds_.assign(n, 0.0f);
  floor_seen_.assign(static_cast<std::size_t>(nxy_) * static_cast<std::size_t>(nxy_), 0);
  const int pxy = nxy_ + 2, pz = nz_ + 2;
  mark_stride_x_ = pz;
  mark_stride_y_ = static_cast<std::ptrdiff_t>(pxy) * pz;
  mark_.assign(static_cast<std::size_t>(pxy) * static_cast<std::size_t>(mark_stride_y_), 0);
  for (int iy = 0; iy < pxy; ++iy)
    for (int ix = 0; ix < pxy; ++ix)
      for (int iz = 0; iz < pz; ++iz)
        if (ix == 0 || iy == 0 || iz == 0 || ix == pxy - 1 || iy == pxy - 1 || iz == pz - 1)
          mark_[static_cast<std::size_t>(iy * mark_stride_y_ + ix * mark_stride_x_ + iz)] = kPad;
}

Eigen::Vector3d NavigationMap::gridOrigin_W() const {
  const double half = 0.5 * config_.cellsXY() * config_.cell_m;
  return {config_.centre_W.x() - half, config_.centre_W.y() - half, config_.min_z_m};
}

void NavigationMap::reset() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  std::fill(floor_seen_.begin(), floor_seen_.end(), std::uint8_t{0});
}

namespace {

// One Amanatides-Woo walk, set up: the next boundary crossing per axis (t_max), the crossing
// spacing (t_delta), the pointer step per axis, the current mark and the end voxel's mark.
struct WalkState {
  double t_max[3];
  double t_delta[3];
  double t_exit;
  std::ptrdiff_t step[3];
  std::uint8_t* m;
  const std::uint8_t* end;  // nullptr if the segment does not end inside the grid
};

constexpr std::uint8_t kPadMark = 0x80;

// The walk loop: the textbook axis choice (smallest t_max, ties to the lower axis), step for step.
// It needs no bounds checks: a step onto the padding of the mark grid ends the walk, as a step
// out of the grid ends the textbook walk (rounding can put the last crossing before t_exit).
void runWalk(const WalkState& w, std::uint8_t pass_mark, std::uint8_t end_mark) {
  std::uint8_t* m = w.m;
  const std::uint8_t* const end = w.end;
  double tx = w.t_max[0], ty = w.t_max[1], tz = w.t_max[2];
  const double dx = w.t_delta[0], dy = w.t_delta[1], dz = w.t_delta[2], t_exit = w.t_exit;
  const std::ptrdiff_t sx = w.step[0], sy = w.step[1], sz = w.step[2];
#define APM_NAV_STEP(t, d, s)      \
  {                                \
    if ((t) > t_exit) return;      \
    m += (s);                      \
    if (*m & kPadMark) return;     \
    (t) += (d);                    \
  }
  for (;;) {
    if (m == end) {
      *m = static_cast<std::uint8_t>(*m | end_mark);
      return;
    }
    *m = static_cast<std::uint8_t>(*m | pass_mark);
    if (ty < tx) {
      if (tz < ty) APM_NAV_STEP(tz, dz, sz) else APM_NAV_STEP(ty, dy, sy)
    } else {
      if (tz < tx) APM_NAV_STEP(tz, dz, sz) else APM_NAV_STEP(tx, dx, sx)
    }
  }
#undef APM_NAV_STEP
}

}  // namespace

void NavigationMap::walk(const Eigen::Vector3d& g0, const Eigen::Vector3d& g1,
                         std::uint8_t pass_mark, std::uint8_t end_mark, std::uint8_t* marks) const {
  // The arithmetic (clipping, start voxel, t_max, t_delta) is that of the textbook walk, so the
  // voxel set does not depend on how the loop is written; only the bookkeeping is cheaper (a
  // pointer into the padded mark grid, no bounds checks, no end-voxel coordinate compare).
  const double dir[3] = {g1.x() - g0.x(), g1.y() - g0.y(), g1.z() - g0.z()};
  const double gs[3] = {g0.x(), g0.y(), g0.z()};
  const int n[3] = {nxy_, nxy_, nz_};
  double t_enter = 0.0, t_exit = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.0) {
      if (gs[a] < 0.0 || gs[a] >= n[a]) return;
      continue;
    }
    double ta = (0.0 - gs[a]) / dir[a], tb = (n[a] - gs[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t_enter = std::max(t_enter, ta);
    t_exit = std::min(t_exit, tb);
  }
  if (t_enter > t_exit) return;
  const std::ptrdiff_t stride[3] = {mark_stride_x_, mark_stride_y_, 1};
  WalkState w;
  w.t_exit = t_exit;
  std::ptrdiff_t offset = 0;
  for (int a = 0; a < 3; ++a) {
    const double p = gs[a] + t_enter * dir[a];
    const int v = std::clamp(static_cast<int>(std::floor(p)), 0, n[a] - 1);
    offset += (v + 1) * stride[a];  // + 1: padding
    if (dir[a] > 0.0) {
      w.step[a] = stride[a];
      w.t_delta[a] = 1.0 / dir[a];
      w.t_max[a] = t_enter + (v + 1 - p) / dir[a];
    } else if (dir[a] < 0.0) {
      w.step[a] = -stride[a];
      w.t_delta[a] = -1.0 / dir[a];
      w.t_max[a] = t_enter + (v - p) / dir[a];
    } else {
      w.step[a] = 0;
      w.t_delta[a] = std::numeric_limits<double>::infinity();
      w.t_max[a] = std::numeric_limits<double>::infinity();
    }
  }
  // The end voxel, if the segment ends inside the grid (else a pointer the walk never reaches).
  w.m = marks + offset;
  w.end = nullptr;
  if (t_exit >= 1.0) {
    std::ptrdiff_t e_offset = 0;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const int e = static_cast<int>(std::floor(g1[a]));
      if (e < 0 || e >= n[a]) inside = false;
      e_offset += (e + 1) * stride[a];
    }
    if (inside) w.end = marks + e_offset;
  }
  runWalk(w, pass_mark, end_mark);
}

void NavigationMap::applyMarks(int iy_begin, int iy_end, std::uint8_t* const* extra,
                               int n_extra) {
  const float hit = config_.log_odds_hit, miss = config_.log_odds_miss;
  const float lo = config_.log_odds_min, hi = config_.log_odds_max;
  const std::size_t nz = static_cast<std::size_t>(nz_);
  for (int iy = iy_begin; iy < iy_end; ++iy) {
    for (int ix = 0; ix < nxy_; ++ix) {
      const std::ptrdiff_t column = (iy + 1) * mark_stride_y_ + (ix + 1) * mark_stride_x_ + 1;
      std::uint8_t* mk = mark_.data() + column;
      // Other threads' marks of this column first (OR: hit wins, as in one pass), cleared.
      for (int e = 0; e < n_extra; ++e) {
        std::uint8_t* xk = extra[e] + column;
        for (std::size_t iz = 0; iz < nz; ++iz) {
          mk[iz] = static_cast<std::uint8_t>(mk[iz] | xk[iz]);
          xk[iz] = 0;
        }
      }
      // Skip untouched columns a word at a time.
      std::uint64_t any = 0;
      std::size_t k = 0;
      for (; k + 8 <= nz; k += 8) {
        std::uint64_t w;
        std::memcpy(&w, mk + k, 8);
        any |= w;
      }
      for (; k < nz; ++k) any |= mk[k];
      if (any == 0) continue;
      float* l = log_odds_.data() + index(ix, iy, 0);
      for (std::size_t iz = 0; iz < nz; ++iz) {
        const std::uint8_t mz = mk[iz];
        if (mz == 0) continue;
        l[iz] = std::clamp(l[iz] + ((mz & kHit) ? hit : miss), lo, hi);
        mk[iz] = 0;
      }
    }
  }
}

void NavigationMap::integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                              const Eigen::Isometry3d& T_W_C) {
  integrate(depth, intrinsics, T_W_C, 1);
}

void NavigationMap::integrate(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                              const Eigen::Isometry3d& T_W_C, int num_threads) {
  if (const std::string err = intrinsics.validate(); !err.empty())
    throw std::invalid_argument("NavigationMap::integrate: intrinsics: " + err);
  if (depth.width_px != intrinsics.width_px || depth.height_px != intrinsics.height_px ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width_px) *
                                  static_cast<std::size_t>(depth.height_px))
    throw std::invalid_argument("NavigationMap::integrate: depth image size does not match intrinsics");
  if (!T_W_C.matrix().allFinite())
    throw std::invalid_argument("NavigationMap::integrate: T_W_C must be finite");
  const Eigen::Vector3d o = T_W_C.translation();
  const Eigen::Vector3d g_o = toGrid(o);
  const Eigen::Matrix3d R = T_W_C.linear();
  const int stride = config_.pixel_stride;
  const int cols = (depth.width_px + stride - 1) / stride;
  const int rows = (depth.height_px + stride - 1) / stride;
  const bool fill = config_.surface_fill_max_gap_m > 0.0;
  // Obstacle end points per sampled pixel (NaN where the ray did not end on an obstacle).
  if (fill)
    ends_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows),
                 Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  // Rays from the camera: when both ends lie inside the grid, the textbook clipping gives
  // t_enter = 0 and t_exit = 1 exactly (fl is monotone), so the start voxel and the numerators of
  // the first crossings are the same for every ray of the image; only the end voxel and the
  // divisions by the direction remain per ray. Otherwise the general walk runs.
  const int n[3] = {nxy_, nxy_, nz_};
  const std::ptrdiff_t mstride[3] = {mark_stride_x_, mark_stride_y_, 1};
  bool cam_inside = true;
  std::ptrdiff_t cam_offset = 0;
  double num_pos[3], num_neg[3];
  for (int a = 0; a < 3; ++a) {
    if (!(g_o[a] >= 0.0 && g_o[a] < n[a])) cam_inside = false;
    const int c = cam_inside ? static_cast<int>(std::floor(g_o[a])) : 0;
    cam_offset += (c + 1) * mstride[a];
    num_pos[a] = c + 1 - g_o[a];
    num_neg[a] = c - g_o[a];
  }
  const auto walkFromCamera = [&](const Eigen::Vector3d& p_W, std::uint8_t end_mark,
                                  std::uint8_t* marks) {
    const Eigen::Vector3d g1 = toGrid(p_W);
    if (!cam_inside || !(g1.x() >= 0.0 && g1.x() < n[0] && g1.y() >= 0.0 && g1.y() < n[1] &&
                         g1.z() >= 0.0 && g1.z() < n[2])) {
      walk(g_o, g1, kMiss, end_mark, marks);
      return;
    }
    const Eigen::Vector3d dir = g1 - g_o;
    WalkState w;
    w.t_exit = 1.0;
    std::ptrdiff_t e_offset = 0;
    for (int a = 0; a < 3; ++a) {
      e_offset += (static_cast<int>(std::floor(g1[a])) + 1) * mstride[a];
      if (dir[a] > 0.0) {
        w.step[a] = mstride[a];
        w.t_delta[a] = 1.0 / dir[a];
        w.t_max[a] = num_pos[a] / dir[a];
      } else if (dir[a] < 0.0) {
        w.step[a] = -mstride[a];
        w.t_delta[a] = -1.0 / dir[a];
        w.t_max[a] = num_neg[a] / dir[a];
      } else {
        w.step[a] = 0;
        w.t_delta[a] = std::numeric_limits<double>::infinity();
        w.t_max[a] = std::numeric_limits<double>::infinity();
      }
    }
    w.m = marks + cam_offset;
    w.end = marks + e_offset;
    runWalk(w, kMiss, end_mark);
  };
  // Pixel ray components per sampled column and row (as CameraIntrinsics::pixelRay).
  ray_x_.resize(static_cast<std::size_t>(cols));
  ray_y_.resize(static_cast<std::size_t>(rows));
  for (int c = 0; c < cols; ++c) ray_x_[static_cast<std::size_t>(c)] = intrinsics.pixelRay(c * stride, 0).x();
  for (int r = 0; r < rows; ++r) ray_y_[static_cast<std::size_t>(r)] = intrinsics.pixelRay(0, r * stride).y();
  // The rays of sampled rows r_first, r_first + r_step, ..., marking `marks` and `floor`.
  const auto rayRows = [&](int r_first, int r_step, std::uint8_t* marks, std::uint8_t* floor) {
    for (int v = r_first * stride; v < depth.height_px; v += r_step * stride) {
      const float* row = depth.depth_m.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width_px);
      const double ry = ray_y_[static_cast<std::size_t>(v / stride)];
      for (int u = 0; u < depth.width_px; u += stride) {
        const double d = row[u];
        if (!(d > 0.0) || !std::isfinite(d)) continue;
        const Eigen::Vector3d ray_W = R * Eigen::Vector3d(ray_x_[static_cast<std::size_t>(u / stride)], ry, 1.0);
        const double ray_norm = ray_W.norm();
        const double length = d * ray_norm;
        if (length > config_.max_range_m) {
          walkFromCamera(o + ray_W * (config_.max_range_m / ray_norm), 0, marks);
          continue;
        }
        const Eigen::Vector3d p = o + d * ray_W;
        if (p.z() < config_.floor_max_z_m) {
          const Eigen::Vector2d g = (p.head<2>() - origin_W_.head<2>()) / config_.cell_m;
          const int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
          if (ix >= 0 && iy >= 0 && ix < nxy_ && iy < nxy_)
            floor[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nxy_) +
                  static_cast<std::size_t>(ix)] = 1;
          // The end voxel gets nothing, so a floor point never clears its own voxel.
          walkFromCamera(p, 0, marks);
        } else {
          walkFromCamera(p, kHit, marks);
          if (fill)
            ends_[static_cast<std::size_t>(v / stride) * static_cast<std::size_t>(cols) +
                  static_cast<std::size_t>(u / stride)] = p.cast<float>();
        }
      }
    }
  };
  // Surface fill: neighbouring samples on the same surface (end points closer than the gap)
  // also mark the voxels between them as hits, so a surface seen at a grazing angle (a table
  // top from across the room) has no holes between the sparse ray end points. Rows
  // r_first, r_first + r_step, ... with their right and lower neighbours (all rays' end points
  // are known by then).
  const double gap2 = config_.surface_fill_max_gap_m * config_.surface_fill_max_gap_m;
  const auto fillRows = [&](int r_first, int r_step, std::uint8_t* marks) {
    if (!fill) return;
    const auto hitLine = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
      if (!b.allFinite() || (a - b).cast<double>().squaredNorm() > gap2) return;
      walk(toGrid(a.cast<double>()), toGrid(b.cast<double>()), kHit, kHit, marks);
    };
    for (int r = r_first; r < rows; r += r_step)
      for (int c = 0; c < cols; ++c) {
        const Eigen::Vector3f& a = ends_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
        if (!a.allFinite()) continue;
        if (c + 1 < cols) hitLine(a, ends_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c + 1)]);
        if (r + 1 < rows) hitLine(a, ends_[static_cast<std::size_t>(r + 1) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)]);
      }
  };

  // Every voxel's marks are an OR over the rays and lines through it, and the floor cells a
  // union: split over threads (interleaved rows, as far rays cluster in the upper rows; each
  // thread with its own mark grid and floor cells, merged afterwards), the result is the same
  // as in one pass.
  const int threads = std::clamp(num_threads, 1, std::max(1, std::min(rows, nxy_) / 8));
  if (threads == 1) {
    rayRows(0, 1, mark_.data(), floor_seen_.data());
    fillRows(0, 1, mark_.data());
    applyMarks(0, nxy_, nullptr, 0);
    return;
  }
  while (extra_marks_.size() < static_cast<std::size_t>(threads - 1)) {
    extra_marks_.push_back(mark_);  // between images mark_ holds only the padding marks
    extra_floor_.emplace_back(floor_seen_.size(), std::uint8_t{0});
  }
  std::vector<std::uint8_t*> extra(static_cast<std::size_t>(threads - 1));
  for (int t = 0; t + 1 < threads; ++t) extra[static_cast<std::size_t>(t)] = extra_marks_[static_cast<std::size_t>(t)].data();
  std::barrier sync(threads);
  const auto part = [&](int t) {
    std::uint8_t* marks = t == 0 ? mark_.data() : extra[static_cast<std::size_t>(t - 1)];
    std::uint8_t* floor =
        t == 0 ? floor_seen_.data() : extra_floor_[static_cast<std::size_t>(t - 1)].data();
    rayRows(t, threads, marks, floor);
    sync.arrive_and_wait();  // the fill reads end points of the next row
    fillRows(t, threads, marks);
    sync.arrive_and_wait();  // all marks are in
    // Disjoint bands of grid columns: merge the threads' marks and apply them.
    applyMarks(nxy_ * t / threads, nxy_ * (t + 1) / threads, extra.data(), threads - 1);
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) pool.emplace_back(part, t);
  part(0);
  for (auto& th : pool) th.join();
  for (auto& f : extra_floor_)
    for (std::size_t i = 0; i < floor_seen_.size(); ++i) {
      floor_seen_[i] = static_cast<std::uint8_t>(floor_seen_[i] | f[i]);
      f[i] = 0;
    }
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
