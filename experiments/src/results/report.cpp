#include "apm/experiments/report.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace apm::experiments {
namespace {

RateEstimate rate(std::size_t k, std::size_t n) {
  const Interval w = wilsonInterval(k, n);
  return {k, n == 0 ? 0.0 : 100.0 * static_cast<double>(k) / static_cast<double>(n), 100.0 * w.lo,
          100.0 * w.hi};
}

std::size_t policyRank(const std::string& policy) {
  const auto& names = policyNames();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), policy) - names.begin());
}

// Defaults first; then by the first overridden field in Table I's order (q_th, n_stab, w_IG,
// momentum); then by the values, unset before set.
bool overridesBefore(const PolicyOverrides& a, const PolicyOverrides& b) {
  const auto fields = [](const PolicyOverrides& o) {
    const std::array<bool, 4> set{o.quality_threshold.has_value(), o.stable_window.has_value(),
                                  o.ig_weight.has_value(), o.momentum.has_value()};
    const auto count = static_cast<std::size_t>(std::count(set.begin(), set.end(), true));
    const auto first = static_cast<std::size_t>(std::find(set.begin(), set.end(), true) - set.begin());
    return std::make_tuple(count, first, o.quality_threshold, o.stable_window, o.ig_weight,
                           o.momentum);
  };
  return fields(a) < fields(b);
}

}  // namespace

const char* sceneSectionTitle(sim::SceneKind kind) {
  switch (kind) {
    case sim::SceneKind::Simple: return "Simple scenes";
    case sim::SceneKind::Complex: return "Complex scenes";
    case sim::SceneKind::ComplexHard: return "Complex scenes (hard grasps)";
    case sim::SceneKind::ComplexOccluded: return "Complex scenes (occluded target)";
  }
  return "Other scenes";
}

void sortEpisodes(std::vector<EpisodeResult>& results) {
  std::vector<std::pair<std::string, EpisodeResult>> keyed;
  keyed.reserve(results.size());
  for (EpisodeResult& r : results) keyed.emplace_back(cellLabel(r.spec), std::move(r));
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second.spec.scene_kind, a.first, a.second.spec.seed) <
           std::tie(b.second.spec.scene_kind, b.first, b.second.spec.seed);
  });
  results.clear();
  for (auto& k : keyed) results.push_back(std::move(k.second));
}

std::vector<CellSummary> summarize(const std::vector<EpisodeResult>& input) {
  // Sums run in a fixed order (sorted by seed), so the rounding is the same for any input order.
  std::vector<EpisodeResult> results = input;
  sortEpisodes(results);
  std::map<std::pair<sim::SceneKind, std::string>, std::vector<const EpisodeResult*>> groups;
  for (const EpisodeResult& r : results) groups[{r.spec.scene_kind, cellLabel(r.spec)}].push_back(&r);

  std::vector<CellSummary> cells;
  for (const auto& [key, members] : groups) {
    CellSummary c;
    c.scene_kind = key.first;
    c.cell = key.second;
    c.policy = members.front()->spec.policy;
    c.overrides = members.front()->spec.overrides;
    c.n = members.size();
    std::vector<double> distance;
    std::vector<double> views;
    double plan_ms_total = 0.0;
    double steps_total = 0.0;
    double plan_ms_mean_sum = 0.0;
    double wall_sum = 0.0;
    std::size_t failures = 0;
    for (const EpisodeResult* r : members) {
      ++c.outcomes[static_cast<std::size_t>(r->outcome)];
      if (isGraspFailure(r->outcome)) ++failures;
      distance.push_back(r->base_distance_m);
      views.push_back(static_cast<double>(r->views));
      plan_ms_total += r->plan_ms_mean * static_cast<double>(r->steps);
      steps_total += static_cast<double>(r->steps);
      plan_ms_mean_sum += r->plan_ms_mean;
      wall_sum += r->wall_s;
    }
    const double n = static_cast<double>(c.n);
    c.success = rate(c.outcomes[static_cast<std::size_t>(EpisodeOutcome::Success)], c.n);
    c.abort = rate(c.outcomes[static_cast<std::size_t>(EpisodeOutcome::Abort)], c.n);
    c.grasp_failure = rate(failures, c.n);
    c.base_distance_m = meanStd(distance);
    c.views = meanStd(views);
    // Weighted by steps: the mean time of a planning step; episodes without steps count evenly.
    c.plan_ms_per_step = steps_total > 0.0 ? plan_ms_total / steps_total : plan_ms_mean_sum / n;
    c.wall_s_mean = wall_sum / n;
    cells.push_back(std::move(c));
  }
  std::sort(cells.begin(), cells.end(), [](const CellSummary& a, const CellSummary& b) {
    if (a.scene_kind != b.scene_kind) return a.scene_kind < b.scene_kind;
    if (a.policy != b.policy) {
      const std::size_t ra = policyRank(a.policy);
      const std::size_t rb = policyRank(b.policy);
      return ra != rb ? ra < rb : a.policy < b.policy;
    }
    if (overridesBefore(a.overrides, b.overrides)) return true;
    if (overridesBefore(b.overrides, a.overrides)) return false;
    return a.cell < b.cell;
  });
  return cells;
}

}  // namespace apm::experiments
