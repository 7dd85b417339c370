#pragma once
// A sweep: many episodes (policies x scene kinds x seeds x override sets x criteria x grasp
// detectors x presets) run on a thread pool into a ResultStore. It resumes: specs already stored are
// skipped, so an interrupted sweep is finished by running it again. Each episode is stored the moment it finishes.
// Results do not depend on the thread count: the episode function is a pure function of its
// spec, and the store keys every row by (cell label, scene kind, seed).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/episode_runner.hpp"
#include "apm/experiments/result_store.hpp"
#include "apm/experiments/sweep_progress.hpp"

namespace apm::experiments {

// The product a plan is built from. Every override set makes one cell per policy; {} is the
// policy's defaults (Table II); {q_th = 0.7} is a Table I row.
struct SweepGrid {
  std::vector<std::string> policies;
  std::vector<sim::SceneKind> scene_kinds;
  std::uint64_t seed_start = 0;
  std::uint64_t seeds = 0;  // seeds seed_start .. seed_start + seeds - 1 in every cell
  std::vector<PolicyOverrides> override_sets{PolicyOverrides{}};
  // Which criterion decides each episode (and so its retries); each one a cell per policy.
  std::vector<SuccessCriterion> criteria{SuccessCriterion::Reference};
  // Which grasp detector the policies run; each one a cell per policy ("actpermoma vgn").
  std::vector<GraspDetectorKind> detectors{GraspDetectorKind::Geometric};
  // Which preset sets the episodes up (episode_setup.hpp); each one a cell per policy
  // ("actpermoma robot").
  std::vector<Preset> presets{Preset::Reference};
  // Empty when valid: known policies, >= 1 of each list, seeds >= 1 without overflow.
  [[nodiscard]] std::string validate() const;
};

struct SweepPlan {
  std::vector<EpisodeSpec> specs;

  // Seed-major order (every cell gets seed s before any gets s + 1), so a sweep stopped early
  // leaves all cells with about the same number of episodes. Duplicate override sets are dropped.
  // Throws std::invalid_argument when grid.validate() fails.
  [[nodiscard]] static SweepPlan fromGrid(const SweepGrid& grid);
  [[nodiscard]] std::size_t size() const { return specs.size(); }
  // 16 hex digits over the specs in order (FNV-1a): the store's default sweep key.
  [[nodiscard]] std::string fingerprint() const;
};

[[nodiscard]] inline unsigned defaultSweepThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1U : n;
}

struct SweepOptions {
  unsigned threads = defaultSweepThreads();
  // Called after every finished (or failed) episode, one call at a time; must not throw.
  std::function<void(const SweepProgress&)> on_progress;
  std::ostream* progress = nullptr;    // progress line (see ProgressPrinter)
  bool progress_is_terminal = false;   // redraw with \r instead of plain lines
  // Set it (from a signal handler, another thread) to stop: running episodes finish and are
  // stored, no new one starts.
  std::atomic<bool>* stop = nullptr;
  std::string sweep_key;  // stored with every row; empty: the plan's fingerprint
};

struct SweepFailure {
  EpisodeSpec spec;
  std::string error;
};

struct SweepSummary {
  std::size_t planned = 0;
  std::size_t skipped = 0;      // already stored before this run
  std::size_t done = 0;         // run and stored now
  std::size_t failed = 0;       // threw, returned an invalid result, or could not be stored
  std::size_t not_started = 0;  // left when stopped
  bool stopped = false;         // the stop flag ended the sweep before the plan was through
  std::vector<SweepFailure> failures;  // in plan order
};

// Throws std::invalid_argument for an invalid plan (a spec failing validateEpisodeSpec, or the
// same (cell, scene kind, seed) twice) or threads == 0. A failing episode does not stop the
// sweep; its error is recorded and nothing is stored for it, so the next run retries it.
SweepSummary runSweep(const SweepPlan& plan, ResultStore& store, const EpisodeFunction& episode,
                      const SweepOptions& options = {});

}  // namespace apm::experiments
