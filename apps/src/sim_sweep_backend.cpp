#include "apm/app/sim_sweep_backend.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/report.hpp"
#include "apm/experiments/report_csv.hpp"
#include "apm/experiments/report_markdown.hpp"
#include "apm/server/api_error.hpp"

namespace apm::app {
namespace ex = experiments;
using server::ApiError;

namespace {

constexpr std::int64_t kMaxSeedStart = (std::int64_t{1} << 53) - 1;
constexpr std::int64_t kMaxEpisodesPerCell = 100'000;
constexpr std::int64_t kMaxPlanned = 1'000'000;

std::vector<std::string> stringList(const nlohmann::json& spec, const char* field,
                                    std::vector<std::string> fallback) {
  const auto it = spec.find(field);
  if (it == spec.end()) return fallback;
  const std::string name = field;
  if (!it->is_array() || it->empty())
    throw ApiError(400, "bad_request", name + " must be a non-empty array of strings", name);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < it->size(); ++i) {
    if (!(*it)[i].is_string())
      throw ApiError(400, "bad_request", name + " must be a non-empty array of strings",
                     name + "[" + std::to_string(i) + "]");
    out.push_back((*it)[i].get<std::string>());
  }
  return out;
}

// The list's names read by fromString; an unknown one is 422 `refusal`, naming its index.
template <class T>
std::vector<T> namedList(const nlohmann::json& spec, const char* field,
                         std::vector<std::string> fallback, T (*fromString)(const std::string&),
                         const std::string& refusal) {
  const auto names = stringList(spec, field, std::move(fallback));
  std::vector<T> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    try {
      out.push_back(fromString(names[i]));
    } catch (const std::invalid_argument&) {
      throw ApiError(422, "out_of_range", refusal, std::string(field) + "[" + std::to_string(i) + "]");
    }
  }
  return out;
}

// The grid's default presets by name: the default is the experiments' (the paper's setup).
std::vector<std::string> defaultPresetNames() {
  std::vector<std::string> names;
  for (const ex::Preset p : ex::SweepGrid{}.presets) names.emplace_back(ex::toString(p));
  return names;
}

std::int64_t integerField(const nlohmann::json& spec, const char* field, std::int64_t lo,
                          std::int64_t hi, std::int64_t fallback) {
  const auto it = spec.find(field);
  if (it == spec.end()) return fallback;
  if (!it->is_number_integer()) throw ApiError(400, "bad_request", std::string(field) + " must be an integer", field);
  const bool too_big = it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
  const std::int64_t v = too_big ? hi + 1 : it->get<std::int64_t>();
  if (v < lo || v > hi)
    throw ApiError(422, "out_of_range",
                   std::string(field) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                   field);
  return v;
}

std::vector<ex::PolicyOverrides> overrideSets(const nlohmann::json& spec) {
  std::vector<ex::PolicyOverrides> sets{ex::PolicyOverrides{}};  // the defaults: Table II's cell
  const auto it = spec.find("overrides");
  if (it == spec.end()) return sets;
  if (!it->is_array()) throw ApiError(400, "bad_request", "overrides must be an array of objects", "overrides");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string where = "overrides[" + std::to_string(i) + "]";
    if (!(*it)[i].is_object()) throw ApiError(400, "bad_request", where + " must be an object", where);
    try {
      sets.push_back(ex::policyOverridesFromJson((*it)[i], where));
    } catch (const std::exception& e) {
      // "overrides[0].momentum: must be ..." names the field first.
      const std::string what = e.what();
      throw ApiError(422, "out_of_range", what, what.substr(0, what.find(':')));
    }
  }
  return sets;
}

// The plan's episodes as (cell, scene kind, seed): how their stored rows are found again.
using EpisodeKey = std::tuple<std::string, int, std::uint64_t>;
EpisodeKey keyOf(const ex::EpisodeSpec& s) {
  return {ex::cellLabel(s), static_cast<int>(s.scene_kind), s.seed};
}

nlohmann::json rateJson(const ex::RateEstimate& r) {
  return {{"count", r.count}, {"percent", r.percent}, {"lo_percent", r.lo_percent}, {"hi_percent", r.hi_percent}};
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json cellJson(const ex::CellSummary& c) {
  nlohmann::json outcomes;
  for (std::size_t i = 0; i < ex::kOutcomeCount; ++i)
    outcomes[ex::toString(static_cast<ex::EpisodeOutcome>(i))] = c.outcomes[i];
  return {{"scene_kind", sim::sceneKindName(c.scene_kind)},
          {"cell", c.cell},
          {"policy", c.policy},
          {"overrides", ex::toJson(c.overrides)},
          {"n", c.n},
          {"success", rateJson(c.success)},
          {"abort", rateJson(c.abort)},
          {"grasp_failure", rateJson(c.grasp_failure)},
          {"base_distance_m", {{"mean", finiteOrNull(c.base_distance_m.mean)}, {"std", finiteOrNull(c.base_distance_m.std)}}},
          {"views", {{"mean", finiteOrNull(c.views.mean)}, {"std", finiteOrNull(c.views.std)}}},
          {"plan_ms_per_step", c.plan_ms_per_step},
          {"wall_s_mean", c.wall_s_mean},
          {"outcomes", outcomes}};
}

// The spec's field a SweepGrid::validate() message is about: its messages name the grid's parts
// in words ("unknown policy 'x'", "no scene kinds") or start with an override's path
// ("overrides.momentum: ...").
std::string gridErrorField(const std::string& message) {
  static const std::pair<const char*, const char*> kByWords[] = {
      {"polic", "policies"}, {"scene kind", "scene_kinds"}, {"override set", "overrides"},
      {"criteri", "criteria"}, {"detector", "detectors"}, {"preset", "presets"},
      {"seed_start", "seed_start"},
      {"seeds", "episodes"}};
  const std::size_t colon = message.find(':');
  if (colon != std::string::npos && message.find(' ') > colon) return message.substr(0, colon);
  for (const auto& [words, field] : kByWords)
    if (message.find(words) != std::string::npos) return field;
  return "overrides";
}

}  // namespace

ex::SweepGrid sweepGridFromJson(const nlohmann::json& spec, unsigned& threads, unsigned default_threads) {
  static const std::set<std::string> kKnown = {"policies",  "scene_kinds", "episodes", "seed_start",
                                               "criteria",  "detectors",   "presets",   "overrides",
                                               "threads",   "planned",     "cells"};
  if (!spec.is_object()) throw ApiError(400, "bad_request", "the sweep must be a JSON object");
  for (const auto& [key, value] : spec.items())
    if (!kKnown.count(key)) throw ApiError(400, "bad_request", "unknown field '" + key + "'", key);
  ex::SweepGrid grid;
  grid.policies = stringList(spec, "policies", {"naive", "random", "breyer", "actpermoma"});
  for (std::size_t i = 0; i < grid.policies.size(); ++i)
    if (!ex::isKnownPolicy(grid.policies[i]))
      throw ApiError(422, "out_of_range", "unknown policy '" + grid.policies[i] + "'",
                     "policies[" + std::to_string(i) + "]");
  const auto kinds = stringList(spec, "scene_kinds", {"simple", "complex", "complex_hard"});
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    try {
      grid.scene_kinds.push_back(sim::sceneKindFromName(kinds[i]));
    } catch (const std::invalid_argument&) {
      throw ApiError(422, "out_of_range", "unknown scene kind '" + kinds[i] + "' (simple, complex, complex_hard, complex_occluded)",
                     "scene_kinds[" + std::to_string(i) + "]");
    }
  }
  grid.criteria = namedList(spec, "criteria", {"reference"}, ex::successCriterionFromString,
                            "criterion must be reference or physical");
  grid.detectors = namedList(spec, "detectors", {"geometric"}, ex::graspDetectorFromString,
                             "detector must be geometric or vgn");
  grid.presets = namedList(spec, "presets", defaultPresetNames(), ex::presetFromString,
                           "preset must be reference or robot");
  if (!spec.contains("episodes")) throw ApiError(400, "bad_request", "missing field 'episodes' (seeds per cell)", "episodes");
  grid.seeds = static_cast<std::uint64_t>(integerField(spec, "episodes", 1, kMaxEpisodesPerCell, 1));
  grid.seed_start = static_cast<std::uint64_t>(integerField(spec, "seed_start", 0, kMaxSeedStart, 0));
  grid.override_sets = overrideSets(spec);
  threads = static_cast<unsigned>(integerField(spec, "threads", 1, 64, default_threads));
  if (const std::string e = grid.validate(); !e.empty())
    throw ApiError(422, "out_of_range", e, gridErrorField(e));
  return grid;
}

SimSweepBackend::SimSweepBackend(const std::filesystem::path& results_db, RunnerFactory make_runner,
                                 unsigned default_threads)
    : store_(std::make_unique<ex::ResultStore>(results_db)),
      make_runner_(std::move(make_runner)),
      default_threads_(default_threads == 0 ? 1 : default_threads) {
  if (!make_runner_) throw std::invalid_argument("SimSweepBackend: no runner factory");
}

std::shared_ptr<const ex::EpisodeRunner> SimSweepBackend::runner() const {
  std::call_once(once_, [this] { runner_ = make_runner_(); });
  return runner_;
}

nlohmann::json SimSweepBackend::plan(const nlohmann::json& spec) const {
  unsigned threads = 0;
  const ex::SweepGrid grid = sweepGridFromJson(spec, threads, default_threads_);
  const std::size_t cells = grid.policies.size() * grid.override_sets.size() *
                            grid.criteria.size() * grid.detectors.size() * grid.presets.size();
  const std::size_t planned_upper = cells * grid.scene_kinds.size() * grid.seeds;
  if (planned_upper > static_cast<std::size_t>(kMaxPlanned))
    throw ApiError(422, "out_of_range",
                   "the sweep plans " + std::to_string(planned_upper) + " episodes; at most " +
                       std::to_string(kMaxPlanned),
                   "episodes");
  const ex::SweepPlan plan = ex::SweepPlan::fromGrid(grid);
  nlohmann::json labels = nlohmann::json::array();
  std::set<std::string> seen;
  for (const ex::EpisodeSpec& s : plan.specs)
    if (seen.insert(ex::cellLabel(s)).second) labels.push_back(ex::cellLabel(s));
  nlohmann::json overrides = nlohmann::json::array();
  for (std::size_t i = 1; i < grid.override_sets.size(); ++i) overrides.push_back(ex::toJson(grid.override_sets[i]));
  nlohmann::json kinds = nlohmann::json::array();
  for (const sim::SceneKind k : grid.scene_kinds) kinds.push_back(sim::sceneKindName(k));
  nlohmann::json criteria = nlohmann::json::array();
  for (const ex::SuccessCriterion c : grid.criteria) criteria.push_back(ex::toString(c));
  nlohmann::json detectors = nlohmann::json::array();
  for (const ex::GraspDetectorKind d : grid.detectors) detectors.push_back(ex::toString(d));
  nlohmann::json presets = nlohmann::json::array();
  for (const ex::Preset p : grid.presets) presets.push_back(ex::toString(p));
  return {{"policies", grid.policies}, {"scene_kinds", kinds},      {"episodes", grid.seeds},
          {"seed_start", grid.seed_start}, {"criteria", criteria},  {"detectors", detectors},
          {"presets", presets},           {"overrides", overrides}, {"threads", threads},
          {"planned", plan.size()},       {"cells", labels}};
}

server::SweepCounts SimSweepBackend::run(const nlohmann::json& planned_spec, std::atomic<bool>& stop,
                                         const std::function<void(const server::SweepCounts&)>& on_progress) const {
  unsigned threads = 0;
  const ex::SweepPlan plan = ex::SweepPlan::fromGrid(sweepGridFromJson(planned_spec, threads, default_threads_));
  const auto episode_runner = runner();
  ex::SweepOptions options;
  options.threads = threads;
  options.stop = &stop;
  const auto counts = [](const ex::SweepProgress& p) {
    return server::SweepCounts{p.planned, p.skipped, p.done, p.failed, p.elapsed_s};
  };
  server::SweepCounts last;
  options.on_progress = [&](const ex::SweepProgress& p) {
    last = counts(p);
    if (on_progress) on_progress(last);
  };
  const ex::SweepSummary summary =
      ex::runSweep(plan, *store_, [&](const ex::EpisodeSpec& s) { return episode_runner->run(s); }, options);
  last.planned = summary.planned;
  last.skipped = summary.skipped;
  last.done = summary.done;
  last.failed = summary.failed;
  return last;
}

std::string SimSweepBackend::results(const nlohmann::json& planned_spec, const std::string& format) const {
  unsigned threads = 0;
  const ex::SweepPlan plan = ex::SweepPlan::fromGrid(sweepGridFromJson(planned_spec, threads, default_threads_));
  std::set<EpisodeKey> wanted;
  for (const ex::EpisodeSpec& s : plan.specs) wanted.insert(keyOf(s));
  std::vector<ex::EpisodeResult> results;
  for (ex::EpisodeResult& r : store_->all())
    if (wanted.count(keyOf(r.spec))) results.push_back(std::move(r));
  if (format == "episodes.csv") return ex::episodesCsv(results);
  const std::vector<ex::CellSummary> cells = ex::summarize(results);
  if (format == "csv") return ex::summaryCsv(cells);
  if (format == "md") return ex::markdownReport(cells);
  if (format != "json") throw ApiError(422, "out_of_range", "unknown format '" + format + "'", "format");
  nlohmann::json out{{"episodes", results.size()}, {"planned", plan.size()}, {"cells", nlohmann::json::array()}};
  for (const ex::CellSummary& c : cells) out["cells"].push_back(cellJson(c));
  return out.dump();
}

}  // namespace apm::app
