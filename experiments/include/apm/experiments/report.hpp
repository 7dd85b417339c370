#pragma once
// Aggregates of a results table: one CellSummary per (scene kind, cell), with the paper's
// metrics (III-A): SR, AR, GFR in % of episodes with 95% Wilson intervals, d_total and v_total
// as mean ± sample std, and what the rates hide (the outcome breakdown, timing).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/statistics.hpp"

namespace apm::experiments {

inline constexpr std::size_t kOutcomeCount = 7;  // EpisodeOutcome values

struct RateEstimate {
  std::size_t count = 0;
  double percent = 0.0;
  double lo_percent = 0.0;  // 95% Wilson interval
  double hi_percent = 100.0;
};

struct CellSummary {
  sim::SceneKind scene_kind = sim::SceneKind::Simple;
  std::string cell;          // cellLabel
  std::string policy;
  PolicyOverrides overrides;
  std::size_t n = 0;
  RateEstimate success;        // SR
  RateEstimate abort;          // AR
  RateEstimate grasp_failure;  // GFR: every isGraspFailure outcome
  MeanStd base_distance_m;     // d_total
  MeanStd views;               // v_total
  double plan_ms_per_step = 0.0;  // over all planning steps of the cell (step-weighted)
  double wall_s_mean = 0.0;
  std::array<std::size_t, kOutcomeCount> outcomes{};  // indexed by EpisodeOutcome
};

// Sorted by scene kind, then policy in policyNames() order, then overrides (defaults first,
// then q_th, n_stab, w_IG, momentum rows, ascending values): the paper's row order. The result
// does not depend on the order of `results`.
[[nodiscard]] std::vector<CellSummary> summarize(const std::vector<EpisodeResult>& results);

// "Simple scenes", "Complex scenes", "Complex scenes (hard grasps)".
[[nodiscard]] const char* sceneSectionTitle(sim::SceneKind kind);

// The same order as ResultStore::all(): scene kind, cell label, seed.
void sortEpisodes(std::vector<EpisodeResult>& results);

}  // namespace apm::experiments
