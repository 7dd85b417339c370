#include "apm/core/grid_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace apm::core {

GridPath makeGridPath(std::vector<Eigen::Vector2i> cells, const OccupancyGrid& grid) {
  GridPath path;
  path.cells = std::move(cells);
  path.points_W.reserve(path.cells.size());
  path.distance_m.reserve(path.cells.size());
  for (std::size_t i = 0; i < path.cells.size(); ++i) {
    const Eigen::Vector2i& c = path.cells[i];
    path.points_W.push_back(grid.cellCentre_W(c.x(), c.y()));
    if (i == 0) {
      path.distance_m.push_back(0.0);
      continue;
    }
    // Exact step lengths (1 or sqrt(2) cells) rather than point distances, so the length equals
    // the search's cost to the bit whatever the grid origin.
    const Eigen::Vector2i d = c - path.cells[i - 1];
    const bool diagonal = std::abs(d.x()) == 1 && std::abs(d.y()) == 1;
    const double step_m = diagonal ? std::sqrt(2.0) * grid.cellSize_m()
                                   : grid.cellSize_m() * std::sqrt(double(d.squaredNorm()));
    path.distance_m.push_back(path.distance_m.back() + step_m);
  }
  return path;
}

std::vector<Eigen::Vector2d> pathWaypoints(const GridPath& path, int spacing_cells) {
  std::vector<Eigen::Vector2d> out;
  if (path.empty()) return out;
  const std::size_t step = static_cast<std::size_t>(std::max(spacing_cells, 1));
  for (std::size_t i = step; i + 1 < path.size(); i += step) out.push_back(path.points_W[i]);
  out.push_back(path.points_W.back());
  return out;
}

Eigen::Vector2d nextBaseStep_W(const GridPath& path, const Eigen::Vector2d& from_W,
                               int lookahead_cells, double max_step_m) {
  if (path.empty()) return from_W;
  const std::size_t ahead =
      std::min(static_cast<std::size_t>(std::max(lookahead_cells, 0)), path.size() - 1);
  const Eigen::Vector2d d = path.points_W[ahead] - from_W;
  const double n = d.norm();
  if (!(max_step_m > 0.0) || n <= max_step_m) return path.points_W[ahead];
  return from_W + d * (max_step_m / n);
}

}  // namespace apm::core
