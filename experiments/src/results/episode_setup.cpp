#include "apm/experiments/episode_setup.hpp"

#include <array>
#include <stdexcept>
#include <utility>

namespace apm::experiments {
namespace {

template <class E, std::size_t N>
const char* nameOf(const std::array<std::pair<E, const char*>, N>& names, E value) {
  for (const auto& [v, n] : names)
    if (v == value) return n;
  return "unknown";
}

template <class E, std::size_t N>
E valueOf(const std::array<std::pair<E, const char*>, N>& names, const std::string& name,
          const char* what) {
  std::string known;
  for (const auto& [v, n] : names) {
    if (name == n) return v;
    known.append(known.empty() ? "" : ", ").append(n);
  }
  throw std::invalid_argument(std::string("unknown ") + what + " '" + name + "' (known: " + known +
                              ")");
}

template <class E, std::size_t N>
std::vector<std::string> namesOf(const std::array<std::pair<E, const char*>, N>& names) {
  std::vector<std::string> out;
  for (const auto& [v, n] : names) out.emplace_back(n);
  return out;
}

constexpr std::array<std::pair<GraspRule, const char*>, 3> kRuleNames{{
    {GraspRule::Any, "any"},
    {GraspRule::SideOnly, "side_only"},
    {GraspRule::ActPerMoMaSideOnly, "actpermoma_side_only"},
}};
constexpr std::array<std::pair<BaselineArms, const char*>, 3> kArmsNames{{
    {BaselineArms::Reference, "reference"},
    {BaselineArms::Ranked, "ranked"},
    {BaselineArms::LocalYaw, "local_yaw"},
}};
constexpr std::array<std::pair<core::GraspChoice, const char*>, 2> kChoiceNames{{
    {core::GraspChoice::BestReach, "best_reach"},
    {core::GraspChoice::BestQualityReachable, "best_quality_reachable"},
}};
constexpr std::array<std::pair<Preset, const char*>, 2> kPresetNames{{
    {Preset::Reference, "reference"},
    {Preset::Robot, "robot"},
}};

}  // namespace

const char* toString(GraspRule rule) { return nameOf(kRuleNames, rule); }
GraspRule graspRuleFromString(const std::string& name) {
  return valueOf(kRuleNames, name, "grasp rule");
}
const std::vector<std::string>& graspRuleNames() {
  static const std::vector<std::string> names = namesOf(kRuleNames);
  return names;
}

const char* toString(BaselineArms arms) { return nameOf(kArmsNames, arms); }
BaselineArms baselineArmsFromString(const std::string& name) {
  return valueOf(kArmsNames, name, "baseline arms");
}
const std::vector<std::string>& baselineArmsNames() {
  static const std::vector<std::string> names = namesOf(kArmsNames);
  return names;
}

const char* toString(core::GraspChoice choice) { return nameOf(kChoiceNames, choice); }
core::GraspChoice graspChoiceFromString(const std::string& name) {
  return valueOf(kChoiceNames, name, "grasp choice");
}
const std::vector<std::string>& graspChoiceNames() {
  static const std::vector<std::string> names = namesOf(kChoiceNames);
  return names;
}

const char* toString(Preset preset) { return nameOf(kPresetNames, preset); }
Preset presetFromString(const std::string& name) { return valueOf(kPresetNames, name, "preset"); }
const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names = namesOf(kPresetNames);
  return names;
}

EpisodeSetup presetSetup(Preset preset, sim::SceneKind kind) {
  EpisodeSetup s;
  const bool hard = kind == sim::SceneKind::ComplexHard;
  if (preset == Preset::Robot) {
    s.baseline_arms = BaselineArms::Ranked;
    s.exec_check = true;
    s.top_grasps_dropped_in_detector = true;
    s.vgn_reference_postprocess = false;
  }
  s.grasp_rule = hard ? GraspRule::SideOnly : GraspRule::Any;
  s.max_views = hard ? 40 : 30;
  return s;
}

bool isActPerMoMaPolicy(const std::string& policy) {
  return policy == "actpermoma" || policy == "actpermoma_ig_only" ||
         policy == "actpermoma_no_weights";
}

bool dropsTopGrasps(GraspRule rule, const std::string& policy) {
  switch (rule) {
    case GraspRule::Any: return false;
    case GraspRule::SideOnly: return true;
    case GraspRule::ActPerMoMaSideOnly: return isActPerMoMaPolicy(policy);
  }
  return false;
}

}  // namespace apm::experiments
