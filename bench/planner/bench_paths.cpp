// Candidate goals and paths (paper II-A) on the reference scene: the 8 m x 8 m navigation grid at
// 0.08 m (100 x 100), a 0.8 m square table under the target 2 m ahead of the robot, one 0.3 m box
// obstacle at 30 deg bearing, the region behind them unobserved, obstacles inflated by 0.32 m,
// 18 goals at 1.0 m. Registrations only; bench/planner/main.cpp provides main().
//
// BM_AStar_AllGoals/<mode>: sample the 18 goals and plan to every feasible one.
//   mode 0: one A* per goal, Euclidean heuristic (reference); 1: the same, octile heuristic;
//   2: one Dijkstra expansion from the robot serving all goals (GridAStarConfig::multi_goal).
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/occupancy_grid.hpp"
#include "apm/core/path_views.hpp"

namespace {

using namespace apm::core;

const Eigen::Vector3d kPathsTarget_W(2.0, 0.0, 0.85);
const Eigen::Vector2d kPathsRobot_W(0.0, 0.0);

OccupancyGrid pathsSceneGrid() {
  OccupancyGrid grid(100, 100, 0.08, Eigen::Vector2d(-4.0, -4.0), CellState::Free);
  const auto fill = [&](double x0, double y0, double x1, double y1, CellState s) {
    for (int iy = 0; iy < grid.height(); ++iy)
      for (int ix = 0; ix < grid.width(); ++ix) {
        const Eigen::Vector2d c = grid.cellCentre_W(ix, iy);
        if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) grid.set(ix, iy, s);
      }
  };
  fill(2.4, -1.0, 4.0, 1.0, CellState::Unknown);    // shadow behind the table
  fill(1.45, 0.6, 2.0, 1.2, CellState::Unknown);    // shadow behind the box
  fill(1.6, -0.4, 2.4, 0.4, CellState::Occupied);   // table, 0.8 m square
  fill(1.15, 0.6, 1.45, 0.9, CellState::Occupied);  // box obstacle, 1.5 m at 30 deg
  return grid;
}

GridAStarConfig configForMode(std::int64_t mode) {
  GridAStarConfig c;
  c.heuristic = mode == 1 ? GridHeuristic::Octile : GridHeuristic::Euclidean;
  c.multi_goal = mode == 2;
  return c;
}

std::vector<Eigen::Vector2i> feasibleGoalCells(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector2i> cells;
  for (const BaseGoal& g : sampleBaseGoals(kPathsTarget_W.head<2>(), GoalMode::Explore, grid))
    if (g.feasible()) cells.push_back(g.cell);
  return cells;
}

void BM_AStar_SetGrid(benchmark::State& state) {
  const OccupancyGrid grid = pathsSceneGrid();
  GridAStar astar;
  for (auto _ : state) {
    astar.setGrid(grid);  // inflate by 0.32 m + passability mask
    benchmark::DoNotOptimize(astar.planningGrid().cells().data());
  }
}
BENCHMARK(BM_AStar_SetGrid)->Unit(benchmark::kMicrosecond);

void BM_BaseGoals_Sample(benchmark::State& state) {
  const OccupancyGrid grid = pathsSceneGrid();
  for (auto _ : state) {
    std::vector<BaseGoal> goals = sampleBaseGoals(kPathsTarget_W.head<2>(), GoalMode::Explore, grid);
    benchmark::DoNotOptimize(goals.data());
  }
}
BENCHMARK(BM_BaseGoals_Sample)->Unit(benchmark::kMicrosecond);

void BM_AStar_AllGoals(benchmark::State& state) {
  const OccupancyGrid grid = pathsSceneGrid();
  GridAStar astar(configForMode(state.range(0)));
  astar.setGrid(grid);
  const Eigen::Vector2i start = grid.worldToCell(kPathsRobot_W);
  std::int64_t expansions = 0;
  int solved = 0, goals_n = 0;
  double length_m = 0.0;
  for (auto _ : state) {
    const std::vector<Eigen::Vector2i> goals = feasibleGoalCells(grid);
    const GoalPaths out = astar.planToGoals(start, goals);
    benchmark::DoNotOptimize(out.results.data());
    goals_n = static_cast<int>(goals.size());
    solved = out.solvedCount();
    expansions = 0;
    length_m = 0.0;
    for (const PathResult& r : out.results) {
      expansions = astar.config().multi_goal ? r.expansions : expansions + r.expansions;
      length_m += r.path.length_m();
    }
  }
  state.counters["goals"] = goals_n;
  state.counters["solved"] = solved;
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["sum_len_m"] = length_m;
  state.SetLabel(state.range(0) == 0   ? "astar_euclidean"
                 : state.range(0) == 1 ? "astar_octile"
                                       : "multi_goal_dijkstra");
}
BENCHMARK(BM_AStar_AllGoals)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_PathViews(benchmark::State& state) {
  const OccupancyGrid grid = pathsSceneGrid();
  GridAStar astar;
  astar.setGrid(grid);
  const GoalPaths out = astar.planToGoals(grid.worldToCell(kPathsRobot_W), feasibleGoalCells(grid));
  const PathViewConfig config;  // every 0.4 m, heights 1.08 m and 1.42 m
  std::vector<PathView> views;
  std::size_t total = 0;
  for (auto _ : state) {
    total = 0;
    for (const PathResult& r : out.results) {
      if (!r.solved()) continue;
      viewsAlongPath(r.path, kPathsTarget_W, config, views);
      total += views.size();
      benchmark::DoNotOptimize(views.data());
    }
  }
  state.counters["paths"] = out.solvedCount();
  state.counters["views"] = static_cast<double>(total);
}
BENCHMARK(BM_PathViews)->Unit(benchmark::kMicrosecond);

}  // namespace
