#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/random.hpp"

namespace apm::core {
namespace {

constexpr double kCell = 0.08;

// The reference's 8 m x 8 m map at 0.08 m.
OccupancyGrid navGrid(CellState fill = CellState::Free) {
  return OccupancyGrid(100, 100, kCell, Eigen::Vector2d(-4.0, -4.0), fill);
}

TEST(BaseGoals, EighteenGoalsOnTheCircleFacingTheTarget) {
  const Eigen::Vector2d target(0.5, 0.3);
  const OccupancyGrid grid = navGrid();
  for (const GoalMode mode : {GoalMode::Explore, GoalMode::Grasp}) {
    const double radius = mode == GoalMode::Explore ? 1.0 : 0.75;
    const std::vector<BaseGoal> goals = sampleBaseGoals(target, mode, grid);
    ASSERT_EQ(goals.size(), 18u);
    for (int i = 0; i < 18; ++i) {
      const BaseGoal& g = goals[static_cast<std::size_t>(i)];
      EXPECT_EQ(g.index, i);
      EXPECT_EQ(g.status, GoalStatus::Feasible);
      const Eigen::Vector2d p = g.pose_W.position();
      EXPECT_NEAR((p - target).norm(), radius, 1e-12);
      const double expected_az = wrapAngle(i * 20.0 * std::numbers::pi / 180.0);
      EXPECT_NEAR(wrapAngle(g.azimuth_rad - expected_az), 0.0, 1e-12);
      EXPECT_NEAR(wrapAngle(std::atan2(p.y() - target.y(), p.x() - target.x()) - expected_az), 0.0,
                  1e-12);
      // The base's x axis points at the target.
      const Eigen::Vector2d heading(std::cos(g.pose_W.yaw_rad), std::sin(g.pose_W.yaw_rad));
      EXPECT_NEAR(heading.dot((target - p).normalized()), 1.0, 1e-12);
      EXPECT_EQ(g.cell, grid.worldToCell(p));
    }
  }
}

TEST(BaseGoals, ObstaclesWithinTheFootprintBlockGoals) {
  const Eigen::Vector2d target(0.5, 0.3);
  OccupancyGrid grid = navGrid();
  const std::vector<BaseGoal> free_goals = sampleBaseGoals(target, GoalMode::Explore, grid);
  // An obstacle on goal 0, one 4 cells (0.32 m, inside the footprint) from goal 5 and one 5 cells
  // (0.40 m, outside) from goal 10.
  const Eigen::Vector2i c0 = free_goals[0].cell, c5 = free_goals[5].cell, c10 = free_goals[10].cell;
  grid.set(c0.x(), c0.y(), CellState::Occupied);
  grid.set(c5.x() + 4, c5.y(), CellState::Occupied);
  grid.set(c10.x(), c10.y() - 5, CellState::Occupied);
  const std::vector<BaseGoal> goals = sampleBaseGoals(target, GoalMode::Explore, grid);
  EXPECT_EQ(goals[0].status, GoalStatus::Occupied);
  EXPECT_EQ(goals[5].status, GoalStatus::Occupied);
  EXPECT_EQ(goals[10].status, GoalStatus::Feasible);
  // Neighbouring goals are only 0.35 m apart, so an obstacle may block two; blocked is exactly
  // "an obstacle cell centre within 0.32 m of the goal cell centre".
  for (const BaseGoal& g : goals) {
    bool blocked = false;
    for (const Eigen::Vector2i& o : {c0, Eigen::Vector2i(c5.x() + 4, c5.y()),
                                     Eigen::Vector2i(c10.x(), c10.y() - 5)})
      blocked = blocked || (grid.cellCentre_W(o.x(), o.y()) -
                            grid.cellCentre_W(g.cell.x(), g.cell.y())).norm() <= 0.32 + 1e-9;
    EXPECT_EQ(g.status, blocked ? GoalStatus::Occupied : GoalStatus::Feasible)
        << g.index << " " << toString(g.status);
  }
  EXPECT_STREQ(toString(goals[0].status), "Occupied");
}

TEST(BaseGoals, FootprintAgreesWithThePlannersInflatedGrid) {
  Rng rng(99);
  OccupancyGrid grid = navGrid();
  for (int k = 0; k < 400; ++k)
    grid.set(static_cast<int>(rng.uniformInt(0, 99)), static_cast<int>(rng.uniformInt(0, 99)),
             rng.uniform01() < 0.7 ? CellState::Occupied : CellState::Unknown);
  for (const bool unknown_free : {true, false}) {
    GridAStarConfig config;
    config.treat_unknown_as_free = unknown_free;
    GridAStar astar(config);
    astar.setGrid(grid);
    for (int iy = 0; iy < 100; ++iy)
      for (int ix = 0; ix < 100; ++ix) {
        const GoalStatus s = footprintStatus(grid, {ix, iy}, 0.32, unknown_free);
        EXPECT_EQ(s == GoalStatus::Feasible, astar.passable({ix, iy}));
      }
  }
}

TEST(BaseGoals, UnknownCellsCountPerParameter) {
  const Eigen::Vector2d target(0.0, 0.0);
  const OccupancyGrid unknown = navGrid(CellState::Unknown);
  BaseGoalConfig config;  // default: unknown is free, as in the reference
  for (const BaseGoal& g : sampleBaseGoals(target, GoalMode::Explore, unknown, config))
    EXPECT_EQ(g.status, GoalStatus::Feasible);
  config.treat_unknown_as_free = false;
  for (const BaseGoal& g : sampleBaseGoals(target, GoalMode::Explore, unknown, config))
    EXPECT_EQ(g.status, GoalStatus::Unknown);

  // A known obstacle still wins over unknown cells.
  OccupancyGrid mixed = unknown;
  const Eigen::Vector2i c = sampleBaseGoals(target, GoalMode::Grasp, mixed)[3].cell;
  mixed.set(c.x() + 1, c.y(), CellState::Occupied);
  EXPECT_EQ(sampleBaseGoals(target, GoalMode::Grasp, mixed, config)[3].status,
            GoalStatus::Occupied);
}

TEST(BaseGoals, DiagonalNeighbourRule) {
  const Eigen::Vector2d target(0.0, 0.0);
  OccupancyGrid grid = navGrid();
  BaseGoalConfig config;
  config.footprint_radius_m = 0.0;  // cells as they are
  const Eigen::Vector2i c = sampleBaseGoals(target, GoalMode::Explore, grid, config)[2].cell;
  for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 1), Eigen::Vector2i(-1, -1),
                                  Eigen::Vector2i(1, -1), Eigen::Vector2i(-1, 1)})
    grid.set(c.x() + d.x(), c.y() + d.y(), CellState::Occupied);
  EXPECT_EQ(sampleBaseGoals(target, GoalMode::Explore, grid, config)[2].status,
            GoalStatus::Occupied);
  config.require_free_diagonal_neighbour = false;
  EXPECT_EQ(sampleBaseGoals(target, GoalMode::Explore, grid, config)[2].status,
            GoalStatus::Feasible);

  // One free diagonal is enough; unknown diagonals report Unknown when they do not count as free.
  config.require_free_diagonal_neighbour = true;
  grid.set(c.x() + 1, c.y() + 1, CellState::Free);
  EXPECT_EQ(sampleBaseGoals(target, GoalMode::Explore, grid, config)[2].status,
            GoalStatus::Feasible);
  for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 1), Eigen::Vector2i(-1, -1),
                                  Eigen::Vector2i(1, -1), Eigen::Vector2i(-1, 1)})
    grid.set(c.x() + d.x(), c.y() + d.y(), CellState::Unknown);
  config.treat_unknown_as_free = false;
  EXPECT_EQ(sampleBaseGoals(target, GoalMode::Explore, grid, config)[2].status,
            GoalStatus::Unknown);
}

TEST(BaseGoals, GoalsOffTheMapAreFlagged) {
  const OccupancyGrid grid = navGrid();
  const std::vector<BaseGoal> goals = sampleBaseGoals({3.6, 0.0}, GoalMode::Explore, grid);
  int outside = 0;
  for (const BaseGoal& g : goals) {
    const bool off = g.pose_W.x_m >= 4.0;
    EXPECT_EQ(g.status == GoalStatus::OutsideMap, off) << g.index;
    outside += off ? 1 : 0;
  }
  EXPECT_EQ(outside, 7);  // azimuths 0, +-20, +-40, +-60 deg reach past x = 4 m
}

TEST(BaseGoals, ConfigValidation) {
  BaseGoalConfig c;
  EXPECT_TRUE(c.validate().empty());
  EXPECT_DOUBLE_EQ(c.radius_m(GoalMode::Grasp), 0.75);
  c.num_goals = 0;
  EXPECT_NE(c.validate().find("num_goals"), std::string::npos);
  EXPECT_THROW((void)sampleBaseGoals({0, 0}, GoalMode::Explore, navGrid(), c),
               std::invalid_argument);
}

}  // namespace
}  // namespace apm::core
