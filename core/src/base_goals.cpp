#include "apm/core/base_goals.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace apm::core {

const char* toString(GoalStatus status) {
  switch (status) {
    case GoalStatus::Feasible: return "Feasible";
    case GoalStatus::Occupied: return "Occupied";
    case GoalStatus::Unknown: return "Unknown";
    case GoalStatus::OutsideMap: return "OutsideMap";
  }
  return "?";
}

std::string BaseGoalConfig::validate() const {
  std::ostringstream err;
  if (num_goals < 1 || num_goals > 3600) err << "num_goals must be in [1, 3600]; ";
  if (!(explore_radius_m > 0.0) || !std::isfinite(explore_radius_m))
    err << "explore_radius_m must be positive; ";
  if (!(grasp_radius_m > 0.0) || !std::isfinite(grasp_radius_m))
    err << "grasp_radius_m must be positive; ";
  if (!std::isfinite(first_azimuth_rad)) err << "first_azimuth_rad must be finite; ";
  if (!(footprint_radius_m >= 0.0) || !std::isfinite(footprint_radius_m))
    err << "footprint_radius_m must be >= 0; ";
  return err.str();
}

GoalStatus footprintStatus(const OccupancyGrid& observed, const Eigen::Vector2i& cell,
                           double footprint_radius_m, bool treat_unknown_as_free) {
  if (!observed.inBounds(cell.x(), cell.y())) return GoalStatus::OutsideMap;
  // Same disk as OccupancyGrid::inflated, so this agrees with the planner's inflated grid.
  const double r_cells = footprint_radius_m / observed.cellSize_m();
  const int reach = static_cast<int>(std::floor(r_cells + 1e-9));
  const double r2 = r_cells * r_cells + 1e-9;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if (double(dx * dx + dy * dy) <= r2 &&
          observed.at(cell.x() + dx, cell.y() + dy) == CellState::Occupied)
        return GoalStatus::Occupied;
  if (!treat_unknown_as_free && observed.at(cell.x(), cell.y()) == CellState::Unknown)
    return GoalStatus::Unknown;
  return GoalStatus::Feasible;
}

std::vector<BaseGoal> sampleBaseGoals(const Eigen::Vector2d& target_W, GoalMode mode,
                                      const OccupancyGrid& observed, const BaseGoalConfig& config) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("BaseGoalConfig: " + err);
  const double radius = config.radius_m(mode);
  const double step = 2.0 * std::numbers::pi / config.num_goals;
  std::vector<BaseGoal> goals(static_cast<std::size_t>(config.num_goals));
  for (int i = 0; i < config.num_goals; ++i) {
    BaseGoal& g = goals[static_cast<std::size_t>(i)];
    g.index = i;
    g.azimuth_rad = wrapAngle(config.first_azimuth_rad + step * i);
    const Eigen::Vector2d p = target_W + radius * Eigen::Vector2d(std::cos(g.azimuth_rad),
                                                                  std::sin(g.azimuth_rad));
    g.pose_W = Pose2{p.x(), p.y(), wrapAngle(g.azimuth_rad + std::numbers::pi)};
    g.cell = observed.worldToCell(p);
    g.status = footprintStatus(observed, g.cell, config.footprint_radius_m,
                               config.treat_unknown_as_free);
    if (g.status != GoalStatus::Feasible || !config.require_free_diagonal_neighbour) continue;
    // Reference rule. If no diagonal is free, report why: an obstacle beats unknown beats outside.
    GoalStatus worst = GoalStatus::OutsideMap;
    bool any_free = false;
    for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 1), Eigen::Vector2i(-1, -1),
                                    Eigen::Vector2i(1, -1), Eigen::Vector2i(-1, 1)}) {
      const GoalStatus s = footprintStatus(observed, g.cell + d, config.footprint_radius_m,
                                           config.treat_unknown_as_free);
      if (s == GoalStatus::Feasible) {
        any_free = true;
        break;
      }
      if (s == GoalStatus::Occupied || (s == GoalStatus::Unknown && worst == GoalStatus::OutsideMap))
        worst = s;
    }
    if (!any_free) g.status = worst;
  }
  return goals;
}

}  // namespace apm::core
