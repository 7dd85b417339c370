#include "apm/core/astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apm::core {

namespace {

// Neighbour order: four straight moves, then four diagonals (dx, dy).
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
constexpr int kFirstDiagonal = 4;
constexpr std::int64_t kClockEvery = 64;  // expansions between clock reads

// Min-heap order on f alone: a tie-break on g (deeper first) saved about 1 % of the expansions
// but its extra floating-point compare made every heap operation slower, 1.6x overall on the
// reference scene. The heap operations are deterministic, so equal keys need no further order.
struct Worse {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    return a.f > b.f;
  }
};

SearchBudget scaled(const SearchBudget& b, double factor) {
  SearchBudget out;
  out.max_expansions =
      b.max_expansions > 0
          ? static_cast<std::int64_t>(std::ceil(static_cast<double>(b.max_expansions) * factor))
          : 0;
  out.max_time_s = b.max_time_s > 0.0 ? b.max_time_s * factor : 0.0;
  return out;
}

}  // namespace

const char* toString(PathStatus status) {
  switch (status) {
    case PathStatus::Solved: return "Solved";
    case PathStatus::StartBlocked: return "StartBlocked";
    case PathStatus::GoalBlocked: return "GoalBlocked";
    case PathStatus::NoPath: return "NoPath";
    case PathStatus::BudgetExceeded: return "BudgetExceeded";
  }
  return "?";
}

std::string GridAStarConfig::validate() const {
  std::ostringstream err;
  if (!(inflation_radius_m >= 0.0) || !std::isfinite(inflation_radius_m))
    err << "inflation_radius_m must be >= 0; ";
  if (!std::isfinite(max_time_per_goal_s)) err << "max_time_per_goal_s must be finite; ";
  if (min_solved_goals < 0) err << "min_solved_goals must be >= 0; ";
  if (!(budget_retry_factor >= 1.0) || !std::isfinite(budget_retry_factor))
    err << "budget_retry_factor must be >= 1; ";
  if (!(start_recovery_radius_m >= 0.0) || !std::isfinite(start_recovery_radius_m))
    err << "start_recovery_radius_m must be >= 0; ";
  return err.str();
}

int GoalPaths::solvedCount() const {
  return static_cast<int>(std::count_if(results.begin(), results.end(),
                                        [](const PathResult& r) { return r.solved(); }));
}

GridAStar::GridAStar(const Config& config) : config_(config) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("GridAStar::Config: " + err);
}

void GridAStar::setGrid(const OccupancyGrid& observed) {
  setInflatedGrid(observed.inflated(config_.inflation_radius_m));
}

void GridAStar::setInflatedGrid(const OccupancyGrid& inflated) {
  grid_ = inflated;
  const int w = grid_.width(), h = grid_.height();
  stride_ = w + 2;
  const std::size_t n = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(h + 2);
  passable_.assign(n, 0);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix) {
      const CellState s = grid_.at(ix, iy);
      const bool ok = s == CellState::Free ||
                      (s == CellState::Unknown && config_.treat_unknown_as_free);
      passable_[static_cast<std::size_t>(node({ix, iy}))] = ok ? 1 : 0;
    }
  if (g_.size() != n) {
    g_.assign(n, 0.0);
    parent_.assign(n, -1);
    open_gen_.assign(n, 0);
    closed_gen_.assign(n, 0);
    goal_gen_.assign(n, 0);
    gen_ = 0;
  }
  const double cell_m = grid_.cellSize_m();
  for (int k = 0; k < 8; ++k) {
    offsets_[k] = kDy[k] * stride_ + kDx[k];
    step_cost_m_[k] = k >= kFirstDiagonal ? std::sqrt(2.0) * cell_m : cell_m;
  }
}

bool GridAStar::passable(const Eigen::Vector2i& cell) const {
  return grid_.inBounds(cell.x(), cell.y()) &&
         passable_[static_cast<std::size_t>(node(cell))] != 0;
}

std::optional<Eigen::Vector2i> GridAStar::nearestPassable(const Eigen::Vector2i& cell,
                                                          double radius_m) const {
  if (passable(cell)) return cell;
  if (!(radius_m > 0.0) || passable_.empty()) return std::nullopt;
  const double r_cells = radius_m / grid_.cellSize_m();
  const int reach = static_cast<int>(std::floor(r_cells + 1e-9));
  const int r2_max = static_cast<int>(std::floor(r_cells * r_cells + 1e-9));
  std::optional<Eigen::Vector2i> best;
  int best_d2 = r2_max + 1;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const int d2 = dx * dx + dy * dy;
      const Eigen::Vector2i c = cell + Eigen::Vector2i(dx, dy);
      if (d2 < best_d2 && passable(c)) {
        best = c;
        best_d2 = d2;
      }
    }
  return best;
}

void GridAStar::beginSearch() {
  if (++gen_ == 0) {  // wrapped: stale stamps could match again
    std::fill(open_gen_.begin(), open_gen_.end(), 0u);
    std::fill(closed_gen_.begin(), closed_gen_.end(), 0u);
    std::fill(goal_gen_.begin(), goal_gen_.end(), 0u);
    gen_ = 1;
  }
}

template <class Heuristic, class Stop>
GridAStar::Outcome GridAStar::search(std::int32_t start, const Heuristic& h, const Stop& stop,
                                     const SearchBudget& budget, std::int64_t& expansions) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const bool timed = budget.max_time_s > 0.0;
  const std::uint32_t gen = gen_;
  heap_.clear();
  const auto s = static_cast<std::size_t>(start);
  open_gen_[s] = gen;
  g_[s] = 0.0;
  parent_[s] = -1;
  heap_.push_back({h(start % stride_ - 1, start / stride_ - 1), start});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), Worse{});
    const HeapEntry e = heap_.back();
    heap_.pop_back();
    const auto n = static_cast<std::size_t>(e.node);
    if (closed_gen_[n] == gen) continue;  // a stale duplicate (lazy deletion)
    closed_gen_[n] = gen;
    ++expansions;
    if (stop(e.node)) return Outcome::Done;
    const double g = g_[n];
    const int cx = e.node % stride_ - 1, cy = e.node / stride_ - 1;
    for (int k = 0; k < 8; ++k) {
      const auto m = static_cast<std::size_t>(e.node + offsets_[k]);
      if (passable_[m] == 0 || closed_gen_[m] == gen) continue;
      // No corner cutting: both cells beside a diagonal move must be passable.
      if (k >= kFirstDiagonal &&
          (passable_[static_cast<std::size_t>(e.node + kDx[k])] == 0 ||
           passable_[static_cast<std::size_t>(e.node + kDy[k] * stride_)] == 0))
        continue;
      const double ng = g + step_cost_m_[k];
      if (open_gen_[m] == gen && ng >= g_[m]) continue;
      open_gen_[m] = gen;
      g_[m] = ng;
      parent_[m] = e.node;
      const auto mi = static_cast<std::int32_t>(m);
      heap_.push_back({ng + h(cx + kDx[k], cy + kDy[k]), mi});
      std::push_heap(heap_.begin(), heap_.end(), Worse{});
    }
    if (budget.max_expansions > 0 && expansions >= budget.max_expansions)
      return Outcome::OutOfBudget;
    if (timed && expansions % kClockEvery == 0 &&
        std::chrono::duration<double>(Clock::now() - t0).count() > budget.max_time_s)
      return Outcome::OutOfBudget;
  }
  return Outcome::Exhausted;
}

GridPath GridAStar::extractPath(std::int32_t goal) const {
  std::vector<Eigen::Vector2i> cells;
  for (std::int32_t n = goal; n >= 0; n = parent_[static_cast<std::size_t>(n)])
    cells.push_back(cellOf(n));
  std::reverse(cells.begin(), cells.end());
  return makeGridPath(std::move(cells), grid_);
}

PathResult GridAStar::plan(const Eigen::Vector2i& start, const Eigen::Vector2i& goal,
                           const SearchBudget& budget) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PathResult r;
  if (!passable(start)) {
    r.status = PathStatus::StartBlocked;
    return r;
  }
  if (!passable(goal)) {
    r.status = PathStatus::GoalBlocked;
    return r;
  }
  beginSearch();
  const std::int32_t goal_node = node(goal);
  const double cell_m = grid_.cellSize_m();
  const Outcome outcome = [&] {
    const auto stop = [goal_node](std::int32_t n) { return n == goal_node; };
    if (config_.heuristic == GridHeuristic::Octile) {
      const auto h = [&](int x, int y) {
        const double dx = std::abs(x - goal.x()), dy = std::abs(y - goal.y());
        return cell_m * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
      };
      return search(node(start), h, stop, budget, r.expansions);
    }
    const auto h = [&](int x, int y) {
      const double dx = x - goal.x(), dy = y - goal.y();
      return cell_m * std::sqrt(dx * dx + dy * dy);
    };
    return search(node(start), h, stop, budget, r.expansions);
  }();
  switch (outcome) {
    case Outcome::Done:
      r.status = PathStatus::Solved;
      r.path = extractPath(goal_node);
      break;
    case Outcome::Exhausted: r.status = PathStatus::NoPath; break;
    case Outcome::OutOfBudget: r.status = PathStatus::BudgetExceeded; break;
  }
  r.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

std::vector<PathResult> GridAStar::planMany(const Eigen::Vector2i& start,
                                            const std::vector<Eigen::Vector2i>& goals,
                                            const SearchBudget& budget) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<PathResult> results(goals.size());
  if (goals.empty()) return results;
  if (!passable(start)) {
    for (PathResult& r : results) r.status = PathStatus::StartBlocked;
    return results;
  }
  beginSearch();
  const std::uint32_t gen = gen_;
  int remaining = 0;  // distinct passable goal nodes not yet settled
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (!passable(goals[i])) {
      results[i].status = PathStatus::GoalBlocked;
      continue;
    }
    const auto n = static_cast<std::size_t>(node(goals[i]));
    if (goal_gen_[n] != gen) {
      goal_gen_[n] = gen;
      ++remaining;
    }
  }
  if (remaining == 0) return results;
  const auto no_heuristic = [](int, int) { return 0.0; };
  const auto stop = [&](std::int32_t n) {
    const auto i = static_cast<std::size_t>(n);
    if (goal_gen_[i] == gen) {
      goal_gen_[i] = gen - 1;  // settled: count a goal cell shared by two goals once
      --remaining;
    }
    return remaining == 0;
  };
  std::int64_t expansions = 0;
  const Outcome outcome = search(node(start), no_heuristic, stop, budget, expansions);
  const double time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (std::size_t i = 0; i < goals.size(); ++i) {
    PathResult& r = results[i];
    if (r.status == PathStatus::GoalBlocked) continue;
    r.expansions = expansions;
    r.time_s = time_s;
    const std::int32_t n = node(goals[i]);
    if (closed_gen_[static_cast<std::size_t>(n)] == gen) {
      r.status = PathStatus::Solved;
      r.path = extractPath(n);
    } else {
      r.status = outcome == Outcome::OutOfBudget ? PathStatus::BudgetExceeded : PathStatus::NoPath;
    }
  }
  return results;
}

SearchBudget GridAStar::perGoalBudget(double factor) const {
  SearchBudget b;
  b.max_expansions = config_.max_expansions_per_goal;
  b.max_time_s = config_.max_time_per_goal_s;
  return scaled(b, factor);
}

GoalPaths GridAStar::planToGoals(const Eigen::Vector2i& start,
                                 const std::vector<Eigen::Vector2i>& goals) {
  GoalPaths out;
  out.start_cell = start;
  if (!passable(start) && config_.start_recovery_radius_m > 0.0) {
    if (const auto c = nearestPassable(start, config_.start_recovery_radius_m)) {
      out.start_cell = *c;
      out.start_recovered = true;
    }
  }
  // The multi-goal search pays for all goals at once: its budget is the per-goal one times the
  // number of goals (the reference's worst case for the same goals).
  const double n_goals = static_cast<double>(std::max<std::size_t>(goals.size(), 1));
  const auto run = [&](const std::vector<std::size_t>& which, double factor) {
    if (config_.multi_goal) {
      std::vector<Eigen::Vector2i> sub;
      sub.reserve(which.size());
      for (std::size_t i : which) sub.push_back(goals[i]);
      std::vector<PathResult> rs = planMany(out.start_cell, sub, perGoalBudget(factor * n_goals));
      for (std::size_t j = 0; j < which.size(); ++j) out.results[which[j]] = std::move(rs[j]);
    } else {
      const SearchBudget b = perGoalBudget(factor);
      for (std::size_t i : which) out.results[i] = plan(out.start_cell, goals[i], b);
    }
  };
  out.results.resize(goals.size());
  std::vector<std::size_t> all(goals.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  run(all, 1.0);
  if (out.solvedCount() < config_.min_solved_goals) {
    std::vector<std::size_t> again;
    for (std::size_t i = 0; i < goals.size(); ++i)
      if (out.results[i].status == PathStatus::BudgetExceeded) again.push_back(i);
    if (!again.empty()) {
      out.budget_retried = true;
      run(again, config_.budget_retry_factor);
    }
  }
  return out;
}

}  // namespace apm::core
