#pragma once
// A path on the 2D planning grid (what GridAStar returns): 8-connected cells from the start to
// the goal, their centres in world and the distance travelled to each one, and the reference's
// way of following it (each step the base heads for a cell a few cells ahead).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "apm/core/occupancy_grid.hpp"

namespace apm::core {

struct GridPath {
  std::vector<Eigen::Vector2i> cells;     // start first, goal last
  std::vector<Eigen::Vector2d> points_W;  // cell centres
  std::vector<double> distance_m;         // along the path from the start cell; [0] = 0

  [[nodiscard]] bool empty() const { return cells.empty(); }
  [[nodiscard]] std::size_t size() const { return cells.size(); }
  // Sum of the segment lengths (cell size, or sqrt(2) cell sizes for a diagonal step).
  [[nodiscard]] double length_m() const { return distance_m.empty() ? 0.0 : distance_m.back(); }
};

// The path through these cells, with centres and distances from the grid's geometry.
[[nodiscard]] GridPath makeGridPath(std::vector<Eigen::Vector2i> cells, const OccupancyGrid& grid);

// Simplification into waypoints: the centres of cells spacing_cells, 2 * spacing_cells, ... after
// the start, and always the goal (the start itself is omitted; a one-cell path gives the goal).
// Reference: the base heads for a point about 5 cells ahead. spacing_cells < 1 counts as 1.
[[nodiscard]] std::vector<Eigen::Vector2d> pathWaypoints(const GridPath& path,
                                                         int spacing_cells = 5);

// Where the base goes this step: the centre of the cell lookahead_cells ahead of the start (or the
// goal if closer), moved back toward from_W so the step is at most max_step_m (reference: 5 cells,
// 0.3 m). Returns from_W for an empty path.
[[nodiscard]] Eigen::Vector2d nextBaseStep_W(const GridPath& path, const Eigen::Vector2d& from_W,
                                             int lookahead_cells = 5, double max_step_m = 0.3);

}  // namespace apm::core
