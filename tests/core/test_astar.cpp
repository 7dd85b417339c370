#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "apm/core/astar.hpp"
#include "apm/core/grid_path.hpp"
#include "apm/core/random.hpp"

namespace apm::core {
namespace {

constexpr double kCell = 0.08;

bool passableIn(const OccupancyGrid& inflated, bool unknown_free, const Eigen::Vector2i& c) {
  if (!inflated.inBounds(c.x(), c.y())) return false;
  const CellState s = inflated.at(c.x(), c.y());
  return s == CellState::Free || (s == CellState::Unknown && unknown_free);
}

// An independent plain Dijkstra over the same move rules (8-connected, no corner cutting).
double dijkstraCost(const OccupancyGrid& inflated, bool unknown_free, const Eigen::Vector2i& start,
                    const Eigen::Vector2i& goal) {
  const double inf = std::numeric_limits<double>::infinity();
  const int w = inflated.width(), h = inflated.height();
  std::vector<double> dist(static_cast<std::size_t>(w * h), inf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto id = [w](const Eigen::Vector2i& c) { return c.y() * w + c.x(); };
  dist[static_cast<std::size_t>(id(start))] = 0.0;
  open.push({0.0, id(start)});
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(n)]) continue;
    const Eigen::Vector2i c(n % w, n / w);
    if (c == goal) return d;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Eigen::Vector2i m = c + Eigen::Vector2i(dx, dy);
        if (!passableIn(inflated, unknown_free, m)) continue;
        if (dx != 0 && dy != 0 &&
            (!passableIn(inflated, unknown_free, c + Eigen::Vector2i(dx, 0)) ||
             !passableIn(inflated, unknown_free, c + Eigen::Vector2i(0, dy))))
          continue;
        const double nd = d + (dx != 0 && dy != 0 ? std::sqrt(2.0) * kCell : kCell);
        if (nd < dist[static_cast<std::size_t>(id(m))]) {
          dist[static_cast<std::size_t>(id(m))] = nd;
          open.push({nd, id(m)});
        }
      }
  }
  return inf;
}

// A path is valid if it joins start and goal by 8-connected moves over passable cells without
// cutting corners and its distances are the sums of its step lengths.
void expectValidPath(const GridPath& p, const OccupancyGrid& inflated, bool unknown_free,
                     const Eigen::Vector2i& start, const Eigen::Vector2i& goal) {
  ASSERT_FALSE(p.empty());
  ASSERT_EQ(p.cells.size(), p.points_W.size());
  ASSERT_EQ(p.cells.size(), p.distance_m.size());
  EXPECT_EQ(p.cells.front(), start);
  EXPECT_EQ(p.cells.back(), goal);
  EXPECT_EQ(p.distance_m.front(), 0.0);
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(passableIn(inflated, unknown_free, p.cells[i]));
    EXPECT_TRUE(p.points_W[i].isApprox(inflated.cellCentre_W(p.cells[i].x(), p.cells[i].y())));
    if (i == 0) continue;
    const Eigen::Vector2i d = p.cells[i] - p.cells[i - 1];
    ASSERT_LE(std::abs(d.x()), 1);
    ASSERT_LE(std::abs(d.y()), 1);
    ASSERT_NE(d, Eigen::Vector2i::Zero());
    if (d.x() != 0 && d.y() != 0) {
      EXPECT_TRUE(passableIn(inflated, unknown_free, p.cells[i - 1] + Eigen::Vector2i(d.x(), 0)));
      EXPECT_TRUE(passableIn(inflated, unknown_free, p.cells[i - 1] + Eigen::Vector2i(0, d.y())));
    }
    sum += (p.points_W[i] - p.points_W[i - 1]).norm();
    EXPECT_NEAR(p.distance_m[i], sum, 1e-9);
  }
  EXPECT_NEAR(p.length_m(), sum, 1e-9);
}

OccupancyGrid freeGrid(int w, int h) {
  return OccupancyGrid(w, h, kCell, Eigen::Vector2d(-1.0, -2.0), CellState::Free);
}

GridAStarConfig noInflation() {
  GridAStarConfig c;
  c.inflation_radius_m = 0.0;
  c.max_time_per_goal_s = 0.0;
  return c;
}

TEST(AStar, CostEqualsDijkstraOnRandomGrids) {
  Rng rng(20240611);
  int solved = 0, unreachable = 0, blocked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = static_cast<int>(rng.uniformInt(6, 40));
    const int h = static_cast<int>(rng.uniformInt(6, 40));
    OccupancyGrid grid(w, h, kCell, Eigen::Vector2d(rng.uniform(-3, 3), rng.uniform(-3, 3)),
                       CellState::Free);
    const double p_occ = rng.uniform(0.0, 0.3), p_unk = rng.uniform(0.0, 0.3);
    for (int iy = 0; iy < h; ++iy)
      for (int ix = 0; ix < w; ++ix) {
        const double u = rng.uniform01();
        grid.set(ix, iy, u < p_occ ? CellState::Occupied
                                   : (u < p_occ + p_unk ? CellState::Unknown : CellState::Free));
      }
    GridAStarConfig config;
    const double radii[] = {0.0, 0.08, 0.12, 0.32};
    config.inflation_radius_m = radii[rng.uniformInt(0, p_occ < 0.05 ? 3 : 2)];
    config.treat_unknown_as_free = rng.uniform01() < 0.5;
    config.heuristic = rng.uniform01() < 0.5 ? GridHeuristic::Euclidean : GridHeuristic::Octile;
    GridAStar astar(config);
    astar.setGrid(grid);
    const OccupancyGrid inflated = grid.inflated(config.inflation_radius_m);
    const bool uf = config.treat_unknown_as_free;

    std::vector<Eigen::Vector2i> goals;
    Eigen::Vector2i start;
    for (int tries = 0; tries < 20; ++tries) {  // prefer a passable start
      start = {static_cast<int>(rng.uniformInt(0, w - 1)), static_cast<int>(rng.uniformInt(0, h - 1))};
      if (passableIn(inflated, uf, start)) break;
    }
    for (int q = 0; q < 6; ++q) {
      const Eigen::Vector2i goal(static_cast<int>(rng.uniformInt(0, w - 1)),
                                 static_cast<int>(rng.uniformInt(0, h - 1)));
      goals.push_back(goal);
      const PathResult r = astar.plan(start, goal, SearchBudget{});
      if (!passableIn(inflated, uf, start)) {
        EXPECT_EQ(r.status, PathStatus::StartBlocked);
        ++blocked;
        continue;
      }
      if (!passableIn(inflated, uf, goal)) {
        EXPECT_EQ(r.status, PathStatus::GoalBlocked);
        ++blocked;
        continue;
      }
      const double ref = dijkstraCost(inflated, uf, start, goal);
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PathStatus::NoPath) << "trial " << trial;
        EXPECT_TRUE(r.path.empty());
        ++unreachable;
      } else {
        ASSERT_EQ(r.status, PathStatus::Solved) << "trial " << trial;
        EXPECT_NEAR(r.path.length_m(), ref, 1e-9) << "trial " << trial;
        expectValidPath(r.path, inflated, uf, start, goal);
        ++solved;
      }
    }
    // One multi-goal expansion gives the same costs and statuses.
    const std::vector<PathResult> many = astar.planMany(start, goals, SearchBudget{});
    ASSERT_EQ(many.size(), goals.size());
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const PathResult single = astar.plan(start, goals[i], SearchBudget{});
      EXPECT_EQ(many[i].status, single.status) << "trial " << trial;
      if (single.solved()) {
        EXPECT_NEAR(many[i].path.length_m(), single.path.length_m(), 1e-9);
        expectValidPath(many[i].path, inflated, uf, start, goals[i]);
      }
    }
  }
  // The random grids exercise every case.
  EXPECT_GT(solved, 300);
  EXPECT_GT(unreachable, 30);
  EXPECT_GT(blocked, 30);
}

TEST(AStar, DiagonalGapIsNotPassed) {
  // A wall along the anti-diagonal x + y = 10 touches only at corners: 8-connected moves with
  // corner cutting would slip through, ours must not.
  OccupancyGrid grid = freeGrid(11, 11);
  for (int i = 0; i <= 10; ++i) grid.set(i, 10 - i, CellState::Occupied);
  GridAStar astar(noInflation());
  astar.setGrid(grid);
  EXPECT_EQ(astar.plan({0, 0}, {10, 10}, {}).status, PathStatus::NoPath);
  EXPECT_EQ(astar.plan({3, 3}, {4, 4}, {}).status, PathStatus::Solved);

  // One occupied side is enough to forbid the diagonal: around a single obstacle cell the path
  // takes two straight steps (2 cells), not one diagonal (sqrt(2) cells).
  OccupancyGrid one = freeGrid(10, 10);
  one.set(5, 5, CellState::Occupied);
  astar.setGrid(one);
  const PathResult r = astar.plan({4, 5}, {5, 4}, {});
  ASSERT_EQ(r.status, PathStatus::Solved);
  EXPECT_NEAR(r.path.length_m(), 2.0 * kCell, 1e-12);
  EXPECT_EQ(r.path.cells[1], Eigen::Vector2i(4, 4));
}

TEST(AStar, InflationIsRespected) {
  OccupancyGrid grid = freeGrid(60, 40);
  for (int ix = 20; ix < 35; ++ix)
    for (int iy = 5; iy < 30; ++iy) grid.set(ix, iy, CellState::Occupied);  // a table
  grid.set(45, 20, CellState::Occupied);                                   // a leg
  grid.set(10, 22, CellState::Occupied);
  GridAStarConfig config;  // reference 0.32 m
  GridAStar astar(config);
  astar.setGrid(grid);
  const Eigen::Vector2i start(3, 15), goal(56, 15);
  const PathResult r = astar.plan(start, goal, {});
  ASSERT_EQ(r.status, PathStatus::Solved);
  expectValidPath(r.path, grid.inflated(0.32), true, start, goal);
  EXPECT_GT(r.path.length_m(), (goal - start).cast<double>().norm() * kCell);  // it detours
  for (const Eigen::Vector2d& p : r.path.points_W)
    for (int iy = 0; iy < grid.height(); ++iy)
      for (int ix = 0; ix < grid.width(); ++ix)
        if (grid.at(ix, iy) == CellState::Occupied) {
          EXPECT_GT((p - grid.cellCentre_W(ix, iy)).norm(), 0.32 - 1e-9);
        }
}

TEST(AStar, BudgetExceeded) {
  const OccupancyGrid grid = freeGrid(200, 200);
  GridAStar astar(noInflation());
  astar.setGrid(grid);
  SearchBudget few;
  few.max_expansions = 5;
  const PathResult r = astar.plan({2, 2}, {190, 180}, few);
  EXPECT_EQ(r.status, PathStatus::BudgetExceeded);
  EXPECT_EQ(r.expansions, 5);
  EXPECT_TRUE(r.path.empty());

  SearchBudget instant;
  instant.max_time_s = 1e-12;  // read after 64 expansions; the path needs about 190
  EXPECT_EQ(astar.plan({2, 2}, {190, 180}, instant).status, PathStatus::BudgetExceeded);
  EXPECT_EQ(astar.planMany({2, 2}, {{190, 180}, {3, 2}}, few)[0].status,
            PathStatus::BudgetExceeded);
  EXPECT_EQ(astar.plan({2, 2}, {190, 180}, {}).status, PathStatus::Solved);
}

TEST(AStar, StartAndGoalBlocked) {
  OccupancyGrid grid = freeGrid(20, 20);
  grid.set(5, 5, CellState::Occupied);
  grid.set(12, 12, CellState::Unknown);
  GridAStarConfig config = noInflation();
  GridAStar astar(config);
  astar.setGrid(grid);
  EXPECT_EQ(astar.plan({5, 5}, {1, 1}, {}).status, PathStatus::StartBlocked);
  EXPECT_EQ(astar.plan({5, 5}, {5, 5}, {}).status, PathStatus::StartBlocked);
  EXPECT_EQ(astar.plan({1, 1}, {5, 5}, {}).status, PathStatus::GoalBlocked);
  EXPECT_EQ(astar.plan({1, 1}, {20, 3}, {}).status, PathStatus::GoalBlocked);   // outside
  EXPECT_EQ(astar.plan({-1, 3}, {1, 1}, {}).status, PathStatus::StartBlocked);  // outside
  EXPECT_EQ(astar.plan({1, 1}, {12, 12}, {}).status, PathStatus::Solved);       // unknown free
  const PathResult same = astar.plan({3, 4}, {3, 4}, {});
  ASSERT_EQ(same.status, PathStatus::Solved);
  EXPECT_EQ(same.path.size(), 1u);
  EXPECT_EQ(same.path.length_m(), 0.0);

  config.treat_unknown_as_free = false;
  GridAStar strict(config);
  strict.setGrid(grid);
  EXPECT_EQ(strict.plan({1, 1}, {12, 12}, {}).status, PathStatus::GoalBlocked);
  EXPECT_EQ(strict.plan({12, 12}, {1, 1}, {}).status, PathStatus::StartBlocked);
  const std::vector<PathResult> many = strict.planMany({1, 1}, {{12, 12}, {5, 5}, {2, 9}}, {});
  EXPECT_EQ(many[0].status, PathStatus::GoalBlocked);
  EXPECT_EQ(many[1].status, PathStatus::GoalBlocked);
  EXPECT_EQ(many[2].status, PathStatus::Solved);
}

TEST(AStar, FewSolvedGoalsDoubleTheBudgetOnce) {
  const OccupancyGrid grid = freeGrid(60, 60);
  for (const bool multi : {false, true}) {
    GridAStarConfig config = noInflation();
    config.multi_goal = multi;
    config.max_expansions_per_goal = 0;
    const Eigen::Vector2i start(2, 2);
    const std::vector<Eigen::Vector2i> goals{{40, 2}, {2, 40}};  // straight: ~38 expansions each
    GridAStar probe(config);
    probe.setGrid(grid);
    // Expansions each search needs, then a budget that every first try misses and the doubled
    // retry meets.
    const GoalPaths unlimited = probe.planToGoals(start, goals);
    ASSERT_EQ(unlimited.solvedCount(), 2);
    std::int64_t lo = unlimited.results[0].expansions, hi = lo;
    for (const PathResult& r : unlimited.results) {
      lo = std::min(lo, r.expansions);
      hi = std::max(hi, r.expansions);
    }
    const auto n = static_cast<std::int64_t>(multi ? goals.size() : 1);
    config.max_expansions_per_goal = (hi + 2 * n - 1) / (2 * n);
    ASSERT_LT(config.max_expansions_per_goal * n, lo);
    GridAStar astar(config);
    astar.setGrid(grid);
    const GoalPaths out = astar.planToGoals(start, goals);
    EXPECT_TRUE(out.budget_retried);
    EXPECT_EQ(out.solvedCount(), 2) << "multi " << multi;

    // Without the retry the same budget drops them.
    config.min_solved_goals = 0;
    GridAStar no_retry(config);
    no_retry.setGrid(grid);
    const GoalPaths dropped = no_retry.planToGoals(start, goals);
    EXPECT_FALSE(dropped.budget_retried);
    for (const PathResult& r : dropped.results) EXPECT_EQ(r.status, PathStatus::BudgetExceeded);
  }
}

TEST(AStar, EnoughSolvedGoalsSkipTheRetry) {
  const OccupancyGrid grid = freeGrid(80, 80);
  GridAStarConfig config = noInflation();
  config.multi_goal = false;
  config.max_expansions_per_goal = 20;
  GridAStar astar(config);
  astar.setGrid(grid);
  const GoalPaths out = astar.planToGoals({2, 2}, {{5, 5}, {8, 2}, {2, 9}, {75, 75}});
  EXPECT_FALSE(out.budget_retried);
  EXPECT_EQ(out.solvedCount(), 3);
  EXPECT_EQ(out.results[3].status, PathStatus::BudgetExceeded);
}

TEST(AStar, BlockedStartIsRecoveredWithinRadius) {
  OccupancyGrid grid = freeGrid(40, 40);
  grid.set(20, 20, CellState::Occupied);
  GridAStarConfig config;  // inflation 0.32 m = 4 cells, recovery 0.32 m
  config.max_time_per_goal_s = 0.0;
  GridAStar astar(config);
  astar.setGrid(grid);
  const Eigen::Vector2i start(22, 20);  // 0.16 m from the obstacle: inside the inflated zone
  ASSERT_FALSE(astar.passable(start));
  const GoalPaths out = astar.planToGoals(start, {{35, 35}, {5, 5}});
  EXPECT_TRUE(out.start_recovered);
  EXPECT_TRUE(astar.passable(out.start_cell));
  EXPECT_LE((out.start_cell - start).cast<double>().norm() * kCell, 0.32 + 1e-9);
  // Nearest: 1 cell lower or higher and 2 out (distance^2 5); the lower one comes first.
  EXPECT_EQ(out.start_cell, Eigen::Vector2i(24, 19));
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 40; ++ix)
      if (astar.passable({ix, iy})) {
        EXPECT_GE((Eigen::Vector2i(ix, iy) - start).squaredNorm(), 5);
      }
  ASSERT_EQ(out.solvedCount(), 2);
  EXPECT_EQ(out.results[0].path.cells.front(), out.start_cell);

  config.start_recovery_radius_m = 0.0;
  GridAStar strict(config);
  strict.setGrid(grid);
  const GoalPaths blocked = strict.planToGoals(start, {{35, 35}, {5, 5}});
  EXPECT_FALSE(blocked.start_recovered);
  for (const PathResult& r : blocked.results) EXPECT_EQ(r.status, PathStatus::StartBlocked);
}

TEST(AStar, DeterministicAndReusableAcrossGrids) {
  Rng rng(7);
  OccupancyGrid big = freeGrid(70, 50);
  for (int k = 0; k < 300; ++k)
    big.set(static_cast<int>(rng.uniformInt(0, 69)), static_cast<int>(rng.uniformInt(0, 49)),
            CellState::Occupied);
  GridAStar a(noInflation()), b(noInflation());
  a.setGrid(freeGrid(10, 10));
  (void)a.plan({0, 0}, {9, 9}, {});
  a.setGrid(big);
  b.setGrid(big);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2i s(static_cast<int>(rng.uniformInt(0, 69)),
                            static_cast<int>(rng.uniformInt(0, 49)));
    const Eigen::Vector2i g(static_cast<int>(rng.uniformInt(0, 69)),
                            static_cast<int>(rng.uniformInt(0, 49)));
    const PathResult ra = a.plan(s, g, {}), rb = b.plan(s, g, {});
    EXPECT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.path.cells, rb.path.cells);
    EXPECT_EQ(ra.expansions, rb.expansions);
  }
}

TEST(AStar, ConfigValidation) {
  GridAStarConfig c;
  EXPECT_TRUE(c.validate().empty());
  c.inflation_radius_m = -1.0;
  c.budget_retry_factor = 0.5;
  const std::string err = c.validate();
  EXPECT_NE(err.find("inflation_radius_m"), std::string::npos);
  EXPECT_NE(err.find("budget_retry_factor"), std::string::npos);
  EXPECT_THROW(GridAStar{c}, std::invalid_argument);
  EXPECT_STREQ(toString(PathStatus::BudgetExceeded), "BudgetExceeded");
}

TEST(AStarPathWaypoints, EveryFifthCellAndTheGoal) {
  const OccupancyGrid grid = freeGrid(20, 5);
  std::vector<Eigen::Vector2i> cells;
  for (int i = 0; i <= 11; ++i) cells.emplace_back(i, 2);
  const GridPath path = makeGridPath(cells, grid);
  EXPECT_NEAR(path.length_m(), 11 * kCell, 1e-12);
  const std::vector<Eigen::Vector2d> wps = pathWaypoints(path, 5);
  ASSERT_EQ(wps.size(), 3u);
  EXPECT_TRUE(wps[0].isApprox(grid.cellCentre_W(5, 2)));
  EXPECT_TRUE(wps[1].isApprox(grid.cellCentre_W(10, 2)));
  EXPECT_TRUE(wps[2].isApprox(grid.cellCentre_W(11, 2)));
  EXPECT_EQ(pathWaypoints(makeGridPath({{3, 3}}, grid)).size(), 1u);

  // 5 cells ahead is 0.4 m: the step stops at 0.3 m on the way there.
  const Eigen::Vector2d from = path.points_W[0];
  const Eigen::Vector2d step = nextBaseStep_W(path, from, 5, 0.3);
  EXPECT_NEAR((step - from).norm(), 0.3, 1e-12);
  EXPECT_NEAR(step.y(), from.y(), 1e-12);
  EXPECT_TRUE(nextBaseStep_W(path, from, 3, 0.3).isApprox(grid.cellCentre_W(3, 2)));
  EXPECT_TRUE(nextBaseStep_W(makeGridPath({{3, 3}}, grid), from, 5, 10.0)
                  .isApprox(grid.cellCentre_W(3, 3)));
}

}  // namespace
}  // namespace apm::core
