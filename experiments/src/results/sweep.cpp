#include "apm/experiments/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "apm/experiments/sweep_progress.hpp"

namespace apm::experiments {
namespace {

using SpecKey = std::tuple<std::string, sim::SceneKind, std::uint64_t>;
SpecKey keyOf(const EpisodeSpec& s) { return {cellLabel(s), s.scene_kind, s.seed}; }

std::string describe(const EpisodeSpec& s) {
  return "cell '" + cellLabel(s) + "', scene " + sim::sceneKindName(s.scene_kind) + ", seed " +
         std::to_string(s.seed);
}

}  // namespace

std::string SweepGrid::validate() const {
  if (policies.empty()) return "no policies";
  for (const std::string& p : policies)
    if (!isKnownPolicy(p)) return "unknown policy '" + p + "'";
  if (scene_kinds.empty()) return "no scene kinds";
  if (override_sets.empty()) return "no override sets (use {} for the policy defaults)";
  if (criteria.empty()) return "no success criteria";
  if (detectors.empty()) return "no grasp detectors";
  if (presets.empty()) return "no presets";
  if (seeds == 0) return "seeds must be >= 1";
  if (seed_start > std::numeric_limits<std::uint64_t>::max() - (seeds - 1))
    return "seed_start + seeds overflows 64 bits";
  for (const PolicyOverrides& o : override_sets) {
    EpisodeSpec probe;
    probe.policy = policies.front();
    probe.overrides = o;
    if (std::string err = validateEpisodeSpec(probe); !err.empty()) return err;
  }
  return {};
}

SweepPlan SweepPlan::fromGrid(const SweepGrid& grid) {
  if (std::string err = grid.validate(); !err.empty())
    throw std::invalid_argument("SweepGrid: " + err);
  std::vector<PolicyOverrides> sets;
  for (const PolicyOverrides& o : grid.override_sets)
    if (std::find(sets.begin(), sets.end(), o) == sets.end()) sets.push_back(o);
  std::vector<std::string> policies;
  for (const std::string& p : grid.policies)
    if (std::find(policies.begin(), policies.end(), p) == policies.end()) policies.push_back(p);
  std::vector<sim::SceneKind> kinds;
  for (const sim::SceneKind k : grid.scene_kinds)
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  std::vector<SuccessCriterion> criteria;
  for (const SuccessCriterion c : grid.criteria)
    if (std::find(criteria.begin(), criteria.end(), c) == criteria.end()) criteria.push_back(c);
  std::vector<GraspDetectorKind> detectors;
  for (const GraspDetectorKind d : grid.detectors)
    if (std::find(detectors.begin(), detectors.end(), d) == detectors.end()) detectors.push_back(d);
  std::vector<Preset> presets;
  for (const Preset p : grid.presets)
    if (std::find(presets.begin(), presets.end(), p) == presets.end()) presets.push_back(p);

  SweepPlan plan;
  plan.specs.reserve(static_cast<std::size_t>(grid.seeds) * kinds.size() * policies.size() *
                     sets.size() * criteria.size() * detectors.size() * presets.size());
  for (std::uint64_t i = 0; i < grid.seeds; ++i)
    for (const Preset preset : presets)
      for (const SuccessCriterion criterion : criteria)
        for (const GraspDetectorKind detector : detectors)
          for (const sim::SceneKind kind : kinds)
            for (const std::string& policy : policies)
              for (const PolicyOverrides& o : sets)
                plan.specs.push_back(EpisodeSpec{policy, kind, grid.seed_start + i, o, criterion,
                                                 detector, preset});
  return plan;
}

std::string SweepPlan::fingerprint() const {
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64
  const auto mix = [&h](const std::string& s) {
    for (const char c : s) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
  };
  for (const EpisodeSpec& s : specs)
    mix(cellLabel(s) + '|' + sim::sceneKindName(s.scene_kind) + '|' + std::to_string(s.seed) + '\n');
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 0xF];
  return out;
}

SweepSummary runSweep(const SweepPlan& plan, ResultStore& store, const EpisodeFunction& episode,
                      const SweepOptions& options) {
  if (options.threads == 0) throw std::invalid_argument("runSweep: threads must be >= 1");
  if (!episode) throw std::invalid_argument("runSweep: no episode function");
  std::set<SpecKey> seen;
  for (const EpisodeSpec& s : plan.specs) {
    if (std::string err = validateEpisodeSpec(s); !err.empty())
      throw std::invalid_argument("runSweep: " + describe(s) + ": " + err);
    if (!seen.insert(keyOf(s)).second)
      throw std::invalid_argument("runSweep: the plan holds " + describe(s) + " twice");
  }

  SweepSummary summary;
  summary.planned = plan.size();
  std::vector<std::size_t> pending;  // plan indices not yet stored
  for (std::size_t i = 0; i < plan.specs.size(); ++i) {
    if (store.contains(plan.specs[i]))
      ++summary.skipped;
    else
      pending.push_back(i);
  }
  const std::string sweep_key = options.sweep_key.empty() ? plan.fingerprint() : options.sweep_key;

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::mutex mutex;  // guards summary, failures and the progress output
  std::vector<std::pair<std::size_t, SweepFailure>> failures;
  std::optional<ProgressPrinter> printer;
  if (options.progress) printer.emplace(*options.progress, options.progress_is_terminal);
  const auto progressNow = [&] {
    return SweepProgress{summary.planned, summary.skipped, summary.done, summary.failed, elapsed()};
  };

  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> started{0};
  const auto stopRequested = [&options] { return options.stop && options.stop->load(); };
  const auto worker = [&] {
    for (;;) {
      if (stopRequested()) return;
      const std::size_t slot = next.fetch_add(1);
      if (slot >= pending.size()) return;
      started.fetch_add(1);
      const std::size_t index = pending[slot];
      const EpisodeSpec& spec = plan.specs[index];
      std::string error;
      try {
        const EpisodeResult result = episode(spec);
        if (!(result.spec == spec))
          error = "the episode function returned a result for another spec (" +
                  describe(result.spec) + ")";
        else if (std::string bad = validateEpisodeResult(result); !bad.empty())
          error = "invalid result: " + bad;
        else
          store.insert(result, sweep_key);
      } catch (const std::exception& e) {
        error = e.what();
      } catch (...) {
        error = "unknown exception";
      }
      const std::lock_guard lock(mutex);
      if (error.empty()) {
        ++summary.done;
      } else {
        ++summary.failed;
        failures.emplace_back(index, SweepFailure{spec, error});
      }
      const SweepProgress p = progressNow();
      if (options.on_progress) options.on_progress(p);
      if (printer) printer->update(p);
    }
  };

  const std::size_t n_threads = std::min<std::size_t>(options.threads, pending.size());
  if (n_threads <= 1) {
    worker();  // no thread for the common small or resumed-to-the-end case
  } else {
    std::vector<std::thread> pool;
    pool.reserve(n_threads);
    for (std::size_t t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }

  summary.not_started = pending.size() - std::min(pending.size(), started.load());
  summary.stopped = summary.not_started > 0;
  std::sort(failures.begin(), failures.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& f : failures) summary.failures.push_back(std::move(f.second));
  if (printer) printer->update(progressNow(), /*final=*/true);
  return summary;
}

}  // namespace apm::experiments
