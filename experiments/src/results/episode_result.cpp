#include "apm/experiments/episode_result.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "apm/experiments/number_format.hpp"

namespace apm::experiments {
namespace {

constexpr std::array<std::pair<EpisodeOutcome, const char*>, 7> kOutcomeNames{{
    {EpisodeOutcome::Success, "success"},
    {EpisodeOutcome::Slipped, "slipped"},
    {EpisodeOutcome::Collided, "collided"},
    {EpisodeOutcome::Missed, "missed"},
    {EpisodeOutcome::NoIk, "no_ik"},
    {EpisodeOutcome::NoArmPlan, "no_arm_plan"},
    {EpisodeOutcome::Abort, "abort"},
}};

constexpr std::array<std::pair<SuccessCriterion, const char*>, 2> kCriterionNames{{
    {SuccessCriterion::Reference, "reference"},
    {SuccessCriterion::Physical, "physical"},
}};

constexpr std::array<std::pair<GraspDetectorKind, const char*>, 2> kDetectorNames{{
    {GraspDetectorKind::Geometric, "geometric"},
    {GraspDetectorKind::Vgn, "vgn"},
}};

bool finiteAtLeastZero(double v) { return std::isfinite(v) && v >= 0.0; }

bool knownOutcome(EpisodeOutcome o) { return static_cast<std::size_t>(o) < kOutcomeNames.size(); }

std::string validateAttempt(const GraspAttempt& a, int steps) {
  if (a.step < 0 || a.step >= steps) return "step: must be in [0, steps)";
  if (!(std::isfinite(a.quality) && a.quality >= 0.0 && a.quality <= 1.0))
    return "quality: must lie in [0, 1]";
  if (!knownOutcome(a.reference) || a.reference == EpisodeOutcome::Abort)
    return "reference: not an attempt outcome";
  if (!knownOutcome(a.physical) || a.physical == EpisodeOutcome::Abort)
    return "physical: not an attempt outcome";
  return {};
}

}  // namespace

const char* toString(EpisodeOutcome outcome) {
  for (const auto& [o, name] : kOutcomeNames)
    if (o == outcome) return name;
  throw std::invalid_argument("toString: EpisodeOutcome value " +
                              std::to_string(static_cast<int>(outcome)) + " out of range");
}

EpisodeOutcome episodeOutcomeFromString(const std::string& name) {
  for (const auto& [o, n] : kOutcomeNames)
    if (name == n) return o;
  throw std::invalid_argument("unknown episode outcome '" + name +
                              "' (known: success, slipped, collided, missed, no_ik, "
                              "no_arm_plan, abort)");
}

const char* toString(SuccessCriterion criterion) {
  for (const auto& [c, name] : kCriterionNames)
    if (c == criterion) return name;
  throw std::invalid_argument("toString: SuccessCriterion value " +
                              std::to_string(static_cast<int>(criterion)) + " out of range");
}

SuccessCriterion successCriterionFromString(const std::string& name) {
  for (const auto& [c, n] : kCriterionNames)
    if (name == n) return c;
  throw std::invalid_argument("unknown success criterion '" + name +
                              "' (known: reference, physical)");
}

bool isGraspFailure(EpisodeOutcome outcome) {
  return outcome != EpisodeOutcome::Success && outcome != EpisodeOutcome::Abort;
}

const std::vector<std::string>& policyNames() {
  static const std::vector<std::string> names = {"naive",      "random",
                                                 "breyer",     "actpermoma",
                                                 "actpermoma_ig_only", "actpermoma_no_weights"};
  return names;
}
const char* toString(GraspDetectorKind detector) {
  for (const auto& [d, name] : kDetectorNames)
    if (d == detector) return name;
  throw std::invalid_argument("toString: GraspDetectorKind value " +
                              std::to_string(static_cast<int>(detector)) + " out of range");
}

GraspDetectorKind graspDetectorFromString(const std::string& name) {
  for (const auto& [d, n] : kDetectorNames)
    if (name == n) return d;
  throw std::invalid_argument("unknown grasp detector '" + name + "' (known: geometric, vgn)");
}

const std::vector<std::string>& graspDetectorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [d, n] : kDetectorNames) out.emplace_back(n);
    return out;
  }();
  return names;
}

bool isKnownPolicy(const std::string& name) {
  const auto& names = policyNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string validateEpisodeSpec(const EpisodeSpec& spec) {
  if (!isKnownPolicy(spec.policy)) return "policy: unknown policy '" + spec.policy + "'";
  if (static_cast<std::size_t>(spec.criterion) >= kCriterionNames.size())
    return "criterion: value out of range";
  if (static_cast<std::size_t>(spec.detector) >= kDetectorNames.size())
    return "detector: value out of range";
  const PolicyOverrides& o = spec.overrides;
  if (o.quality_threshold &&
      !(std::isfinite(*o.quality_threshold) && *o.quality_threshold >= 0.0 &&
        *o.quality_threshold <= 1.0))
    return "overrides.quality_threshold: must lie in [0, 1]";
  if (o.stable_window && *o.stable_window < 1) return "overrides.stable_window: must be >= 1";
  if (o.ig_weight && !finiteAtLeastZero(*o.ig_weight))
    return "overrides.ig_weight: must be finite and >= 0";
  if (o.momentum && !finiteAtLeastZero(*o.momentum))
    return "overrides.momentum: must be finite and >= 0";
  if (o.max_views && !(*o.max_views >= 1 && *o.max_views <= 1000))
    return "overrides.max_views: must be in [1, 1000]";
  if (o.grasp_rule && static_cast<std::size_t>(*o.grasp_rule) >= graspRuleNames().size())
    return "overrides.grasp_rule: value out of range";
  if (o.baseline_arms && static_cast<std::size_t>(*o.baseline_arms) >= baselineArmsNames().size())
    return "overrides.baseline_arms: value out of range";
  if (static_cast<std::size_t>(spec.preset) >= presetNames().size())
    return "preset: value out of range";
  return {};
}

EpisodeSetup resolvedSetup(const EpisodeSpec& spec) {
  EpisodeSetup s = presetSetup(spec.preset, spec.scene_kind);
  const PolicyOverrides& o = spec.overrides;
  if (o.max_views) s.max_views = *o.max_views;
  if (o.grasp_rule) s.grasp_rule = *o.grasp_rule;
  if (o.baseline_arms) s.baseline_arms = *o.baseline_arms;
  if (o.exec_check) s.exec_check = *o.exec_check;
  if (o.grasp_choice) s.grasp_choice = *o.grasp_choice;
  if (o.table_check) s.table_check = *o.table_check;
  return s;
}

std::string cellLabel(const EpisodeSpec& spec) {
  std::string label = spec.policy;
  const PolicyOverrides& o = spec.overrides;
  if (o.quality_threshold) label += " q=" + shortestDecimal(*o.quality_threshold);
  if (o.stable_window) label += " n_stab=" + std::to_string(*o.stable_window);
  if (o.ig_weight) label += " w_ig=" + shortestDecimal(*o.ig_weight);
  if (o.momentum) label += " momentum=" + shortestDecimal(*o.momentum);
  if (o.max_views) label += " views=" + std::to_string(*o.max_views);
  if (o.grasp_rule) label += std::string(" rule=") + toString(*o.grasp_rule);
  if (o.baseline_arms) label += std::string(" arms=") + toString(*o.baseline_arms);
  if (o.exec_check) label += std::string(" exec_check=") + (*o.exec_check ? "on" : "off");
  if (o.grasp_choice) label += std::string(" choice=") + toString(*o.grasp_choice);
  if (o.table_check) label += std::string(" table_check=") + (*o.table_check ? "on" : "off");
  if (spec.preset == Preset::Robot) label += " robot";
  if (spec.criterion == SuccessCriterion::Physical) label += " physical";
  if (spec.detector == GraspDetectorKind::Vgn) label += " vgn";
  return label;
}

std::string validateEpisodeResult(const EpisodeResult& r) {
  if (std::string err = validateEpisodeSpec(r.spec); !err.empty()) return "spec." + err;
  if (!knownOutcome(r.outcome)) return "outcome: value out of range";
  if (r.views < 0) return "views: must be >= 0";
  if (r.steps < 0) return "steps: must be >= 0";
  for (std::size_t i = 0; i < r.attempts.size(); ++i)
    if (std::string err = validateAttempt(r.attempts[i], r.steps); !err.empty())
      return "attempts[" + std::to_string(i) + "]." + err;
  const std::array<std::pair<const char*, double>, 4> reals{{
      {"base_distance_m", r.base_distance_m},
      {"plan_ms_mean", r.plan_ms_mean},
      {"plan_ms_max", r.plan_ms_max},
      {"wall_s", r.wall_s},
  }};
  for (const auto& [name, v] : reals)
    if (!finiteAtLeastZero(v)) return std::string(name) + ": must be finite and >= 0";
  return {};
}

}  // namespace apm::experiments
