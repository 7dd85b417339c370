#include "apm/experiments/report_csv.hpp"

#include <cmath>
#include <optional>
#include <type_traits>

#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/number_format.hpp"

namespace apm::experiments {
namespace {

std::string joinRow(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += csvField(fields[i]);
  }
  line += '\n';
  return line;
}

template <typename T>
std::string optionalText(const std::optional<T>& v) {
  if (!v) return "";
  if constexpr (std::is_integral_v<T>)
    return std::to_string(*v);
  else
    return shortestDecimal(*v);
}

std::string fixed4(double v) { return std::isfinite(v) ? fixedDecimal(v, 4) : ""; }

}  // namespace

std::string csvField(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
  std::string out = "\"";
  for (const char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string episodesCsv(const std::vector<EpisodeResult>& input) {
  std::vector<EpisodeResult> results = input;
  sortEpisodes(results);
  std::string csv = joinRow({"scene_kind", "cell", "policy", "seed", "quality_threshold",
                             "stable_window", "ig_weight", "momentum", "criterion", "detector",
                             "preset", "grasp_rule", "baseline_arms", "exec_check", "grasp_choice",
                             "table_check", "max_views",
                             "outcome",
                             "detail", "views", "base_distance_m", "steps", "grasp_attempts",
                             "grasp_quality", "plan_ms_mean", "plan_ms_max", "wall_s",
                             "attempts_json", "config_json"});
  for (const EpisodeResult& r : results) {
    const PolicyOverrides& o = r.spec.overrides;
    const EpisodeSetup setup = resolvedSetup(r.spec);  // what the episode ran with
    csv += joinRow({sim::sceneKindName(r.spec.scene_kind), cellLabel(r.spec), r.spec.policy,
                    std::to_string(r.spec.seed), optionalText(o.quality_threshold),
                    optionalText(o.stable_window), optionalText(o.ig_weight),
                    optionalText(o.momentum), toString(r.spec.criterion),
                    toString(r.spec.detector), toString(r.spec.preset),
                    toString(setup.grasp_rule), toString(setup.baseline_arms),
                    setup.exec_check ? "true" : "false", toString(setup.grasp_choice),
                    setup.table_check ? "true" : "false", std::to_string(setup.max_views),
                    toString(r.outcome),
                    r.detail, std::to_string(r.views), shortestDecimal(r.base_distance_m),
                    std::to_string(r.steps), std::to_string(r.graspAttempts()),
                    shortestDecimal(r.lastGraspQuality()), shortestDecimal(r.plan_ms_mean),
                    shortestDecimal(r.plan_ms_max), shortestDecimal(r.wall_s),
                    toJson(r.attempts).dump(), r.config_json});
  }
  return csv;
}

std::string summaryCsv(const std::vector<CellSummary>& cells) {
  std::vector<std::string> header = {"scene_kind", "cell", "policy", "n"};
  for (const char* rate : {"sr", "ar", "gfr"})
    for (const char* part : {"_pct", "_lo95_pct", "_hi95_pct"}) header.push_back(std::string(rate) + part);
  for (const char* col : {"d_total_mean_m", "d_total_std_m", "v_total_mean", "v_total_std",
                          "plan_ms_per_step", "wall_s_mean"})
    header.emplace_back(col);
  for (std::size_t o = 0; o < kOutcomeCount; ++o)
    header.emplace_back(toString(static_cast<EpisodeOutcome>(o)));

  std::string csv = joinRow(header);
  for (const CellSummary& c : cells) {
    std::vector<std::string> row = {sim::sceneKindName(c.scene_kind), c.cell, c.policy,
                                    std::to_string(c.n)};
    for (const RateEstimate* r : {&c.success, &c.abort, &c.grasp_failure}) {
      row.push_back(fixed4(r->percent));
      row.push_back(fixed4(r->lo_percent));
      row.push_back(fixed4(r->hi_percent));
    }
    for (const double v : {c.base_distance_m.mean, c.base_distance_m.std, c.views.mean, c.views.std,
                           c.plan_ms_per_step, c.wall_s_mean})
      row.push_back(fixed4(v));
    for (const std::size_t count : c.outcomes) row.push_back(std::to_string(count));
    csv += joinRow(row);
  }
  return csv;
}

}  // namespace apm::experiments
