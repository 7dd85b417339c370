#include "apm/core/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apm::core {

OccupancyGrid::OccupancyGrid(int width_cells, int height_cells, double cell_m,
                             const Eigen::Vector2d& origin_W, CellState fill)
    : width_(width_cells), height_(height_cells), cell_m_(cell_m), origin_W_(origin_W) {
  if (width_cells <= 0 || height_cells <= 0 || !(cell_m > 0.0) || !std::isfinite(cell_m) ||
      !origin_W.allFinite())
    throw std::invalid_argument("OccupancyGrid: sizes must be positive and origin finite");
  cells_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), fill);
}

Eigen::Vector2i OccupancyGrid::worldToCell(const Eigen::Vector2d& p_W) const {
  const Eigen::Vector2d g = (p_W - origin_W_) / cell_m_;
  return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y()))};
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

OccupancyGrid OccupancyGrid::inflated(double radius_m) const {
  OccupancyGrid out = *this;
  if (!(radius_m > 0.0)) return out;
  const int reach = static_cast<int>(std::floor(radius_m / cell_m_ + 1e-9));
  const double r2 = (radius_m / cell_m_) * (radius_m / cell_m_) + 1e-9;
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      if (at(ix, iy) != CellState::Occupied) continue;
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx)
          if (double(dx * dx + dy * dy) <= r2) out.set(ix + dx, iy + dy, CellState::Occupied);
    }
  }
  return out;
}

}  // namespace apm::core
