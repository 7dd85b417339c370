#pragma once
// Shortest paths for the base on the 2D planning grid (paper II-A: "we plan over discretized
// grids with A*"): 8-connected moves costing one cell size, or sqrt(2) cell sizes diagonally,
// over the observed OccupancyGrid with its Occupied cells inflated by the robot's radius.
//
// - Passable: in bounds, and the inflated cell is Free, or Unknown when treat_unknown_as_free.
// - No corner cutting: a diagonal move also needs both cells it passes between passable.
// - A single goal uses A* with a Euclidean (reference) or octile heuristic; both are consistent,
//   so the cost found is optimal. Several goals can share one Dijkstra expansion from the start
//   (planMany, multi_goal): same costs, one search, but slower when the goals surround the
//   target (see bench/planner/bench_paths.cpp).
// - Every search has a budget in expansions and in time; running out gives BudgetExceeded and
//   the goal is dropped (the reference times each goal out after 30 ms and never waits).
//   The time budget reads the steady clock every 64 expansions; results are deterministic as long
//   as the time budget does not fire (a full 100 x 100 grid takes well under a millisecond here),
//   and max_time_per_goal_s = 0 turns it off for bit-for-bit reproducible runs.
// One GridAStar keeps its buffers (scores, parents, a binary heap, generation-stamped open and
// closed sets) across searches, so planning to all goals allocates only the returned paths.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apm/core/grid_path.hpp"
#include "apm/core/occupancy_grid.hpp"

namespace apm::core {

enum class PathStatus : std::uint8_t { Solved, StartBlocked, GoalBlocked, NoPath, BudgetExceeded };
[[nodiscard]] const char* toString(PathStatus status);

enum class GridHeuristic : std::uint8_t {
  Euclidean,  // reference
  Octile,     // exact distance on an empty 8-connected grid: tighter, fewer expansions
};

struct SearchBudget {
  std::int64_t max_expansions = 0;  // <= 0: unlimited
  double max_time_s = 0.0;          // <= 0: unlimited
};

struct PathResult {
  PathStatus status = PathStatus::NoPath;
  GridPath path;                // start to goal; empty unless Solved
  std::int64_t expansions = 0;  // nodes closed by the search that produced this result
  double time_s = 0.0;          // wall time of that search
  [[nodiscard]] bool solved() const { return status == PathStatus::Solved; }
};

// GridAStar::Config.
struct GridAStarConfig {
  double inflation_radius_m = 0.32;  // reference: obstacles inflated by 0.32 m (TIAGo++ 0.27 m + margin)
  // The reference rasterises known obstacles only, so everything else is free; with a map built
  // from depth, false keeps the base in observed free space.
  bool treat_unknown_as_free = true;
  GridHeuristic heuristic = GridHeuristic::Euclidean;
  std::int64_t max_expansions_per_goal = 10000;  // one full 100 x 100 grid
  double max_time_per_goal_s = 0.030;            // reference: 30 ms per goal
  // planToGoals: if fewer goals than this are solved, the goals that ran out of budget are
  // planned once more with budget_retry_factor times the budget (reference: < 3 -> doubled).
  int min_solved_goals = 3;
  double budget_retry_factor = 2.0;
  // planToGoals: one Dijkstra expansion from the start serving all goals (budget: the per-goal
  // budget times the number of goals) instead of one A* per goal. Off: on the reference scene
  // the goals surround the target, so the Dijkstra disk closes more cells (about 6100) than the
  // 15 A* searches together (about 3800) and takes about 1.2x as long (bench_paths).
  bool multi_goal = false;
  // planToGoals: a start that is not passable (the robot inside the inflated zone) is replaced by
  // the nearest passable cell within this radius (0: off, StartBlocked). The reference steps
  // away from the target until it leaves the obstacle.
  double start_recovery_radius_m = 0.32;

  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const GridAStarConfig&) const = default;
};

// planToGoals' answer: one result per goal, in the goals' order.
struct GoalPaths {
  std::vector<PathResult> results;
  Eigen::Vector2i start_cell = Eigen::Vector2i::Zero();  // where the paths start
  bool start_recovered = false;  // start_cell differs from the requested start
  bool budget_retried = false;   // the fewer-than-min_solved_goals retry ran
  [[nodiscard]] int solvedCount() const;
};

class GridAStar {
 public:
  using Config = GridAStarConfig;

  // Throws std::invalid_argument if config.validate() fails.
  explicit GridAStar(const Config& config = Config{});

  // Inflates the observed grid by inflation_radius_m and makes it the planning grid.
  void setGrid(const OccupancyGrid& observed);
  // The same with an already inflated grid (e.g. shared with another consumer).
  void setInflatedGrid(const OccupancyGrid& inflated);

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const OccupancyGrid& planningGrid() const { return grid_; }
  [[nodiscard]] bool passable(const Eigen::Vector2i& cell) const;
  // The passable cell nearest to `cell` (centre distance, ties in row-major order) within
  // radius_m, or nothing.
  [[nodiscard]] std::optional<Eigen::Vector2i> nearestPassable(const Eigen::Vector2i& cell,
                                                               double radius_m) const;

  // A* from start to goal. StartBlocked / GoalBlocked if either is not passable (start first).
  [[nodiscard]] PathResult plan(const Eigen::Vector2i& start, const Eigen::Vector2i& goal,
                                const SearchBudget& budget);
  // One Dijkstra expansion from start until every goal is settled; the budget covers the whole
  // search. Goals not settled when the budget runs out are BudgetExceeded, unreachable ones
  // NoPath. Each result reports the whole search's expansions and time.
  [[nodiscard]] std::vector<PathResult> planMany(const Eigen::Vector2i& start,
                                                 const std::vector<Eigen::Vector2i>& goals,
                                                 const SearchBudget& budget);
  // Paths from start to every goal with the configured budgets, start recovery and retry.
  [[nodiscard]] GoalPaths planToGoals(const Eigen::Vector2i& start,
                                      const std::vector<Eigen::Vector2i>& goals);

 private:
  struct HeapEntry {  // 16 bytes
    double f;
    std::int32_t node;
  };
  enum class Outcome : std::uint8_t { Done, Exhausted, OutOfBudget };

  [[nodiscard]] std::int32_t node(const Eigen::Vector2i& cell) const {
    return (cell.y() + 1) * stride_ + (cell.x() + 1);
  }
  [[nodiscard]] Eigen::Vector2i cellOf(std::int32_t n) const {
    return {n % stride_ - 1, n / stride_ - 1};
  }
  void beginSearch();
  // The search loop shared by A* and Dijkstra: closes nodes in order of g + h until stop(node)
  // says the search is done, the open set is empty or the budget runs out.
  template <class Heuristic, class Stop>
  Outcome search(std::int32_t start, const Heuristic& h, const Stop& stop,
                 const SearchBudget& budget, std::int64_t& expansions);
  [[nodiscard]] GridPath extractPath(std::int32_t goal) const;
  [[nodiscard]] SearchBudget perGoalBudget(double factor) const;

  Config config_;
  OccupancyGrid grid_;
  int stride_ = 0;                    // padded width: the grid plus a blocked one-cell border
  std::vector<std::uint8_t> passable_;  // padded, so neighbour lookups need no bounds checks
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> open_gen_;    // g_ and parent_ valid iff == gen_
  std::vector<std::uint32_t> closed_gen_;  // closed iff == gen_
  std::vector<std::uint32_t> goal_gen_;    // planMany: a goal node iff == gen_
  std::uint32_t gen_ = 0;
  std::vector<HeapEntry> heap_;
  std::int32_t offsets_[8] = {};
  double step_cost_m_[8] = {};
};

}  // namespace apm::core
