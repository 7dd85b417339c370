#include "sim_parameters.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apm/app/sim_scene_source.hpp"
#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/judge_config_json.hpp"
#include "apm/experiments/number_format.hpp"
#include "apm/experiments/sweep.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/episode_backend.hpp"
#include "apm/sim/scene.hpp"

namespace apm::app {
namespace {

using nlohmann::json;

enum class ParamType { Number, Integer };

bool isActPerMoMa(const std::string& policy) { return policy.rfind("actpermoma", 0) == 0; }
bool everyPolicy(const std::string&) { return true; }
bool actPerMoMaOnly(const std::string& policy) { return isActPerMoMa(policy); }
bool withInformationGain(const std::string& policy) {
  return policy == "breyer" || isActPerMoMa(policy);
}
bool breyerOnly(const std::string& policy) { return policy == "breyer"; }
bool breyerOrRandom(const std::string& policy) { return policy == "breyer" || policy == "random"; }
bool randomOnly(const std::string& policy) { return policy == "random"; }

// One parameter with a range. The bounds are the ones the episode refuses beyond: the policy
// factory's override checks (tighter than the policies' own validate() for the sweep's knobs),
// the runner's view budget, the configs' validate().
struct Parameter {
  const char* path;  // dotted, as nested in the config JSON
  ParamType type;
  double min;
  bool min_exclusive;
  std::optional<double> max;  // none: unbounded
  bool max_exclusive;
  const char* unit;
  const char* description;
  bool (*applies_to)(const std::string& policy);
  // A sweep knob: set on the spec's PolicyOverrides; null: read over the config.
  void (*apply)(experiments::PolicyOverrides&, double);
};

constexpr std::nullopt_t kUnbounded = std::nullopt;
constexpr double kHalfPi = std::numbers::pi / 2.0;

const std::vector<Parameter>& policyParameters() {
  using O = experiments::PolicyOverrides;
  static const std::vector<Parameter> table{
      {"perception.stability.quality_threshold", ParamType::Number, 0.0, true, 1.0, true, "",
       "q_th: a grasp counts (detector and stability check) above this quality; the grasp "
       "detector's threshold follows it",
       everyPolicy, [](O& o, double v) { o.quality_threshold = v; }},
      {"perception.stability.window_steps", ParamType::Integer, 1.0, false, 100.0, false, "steps",
       "n_stab: a grasp must stay above q_th for this many consecutive steps", everyPolicy,
       [](O& o, double v) { o.stable_window = static_cast<int>(v); }},
      {"ig_weight", ParamType::Number, 0.0, false, kUnbounded, false, "",
       "w_IG: weight of the information gain against executability in a path's utility",
       actPerMoMaOnly, [](O& o, double v) { o.ig_weight = v; }},
      {"momentum.grasp_mode_momentum", ParamType::Number, 0.0, false, kUnbounded, false,
       "utility",
       "how much better another path must be to switch to it in grasp mode; explore mode uses "
       "half of it (the reference's gain weight 0.5) unless momentum.explore_momentum is set",
       actPerMoMaOnly, [](O& o, double v) { o.momentum = v; }},
      {"max_views", ParamType::Integer, 1.0, false, 1000.0, false, "views",
       "the episode's view budget: it ends after this many planning steps", everyPolicy, nullptr},
      {"perception.stability.match_radius_vox", ParamType::Integer, 0.0, false, 10.0, false,
       "voxels", "a grasp in the next step within this distance is the same grasp", everyPolicy,
       nullptr},
      {"perception.base_free_radius_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "cells within this radius of the robot's base are free in the navigation map",
       everyPolicy, nullptr},
      {"perception.top_grasp_max_angle_rad", ParamType::Number, 0.0, false, kHalfPi, false, "rad",
       "grasps approaching within this angle of straight down are dropped before the stability "
       "check; the grasp rule sets it (pi/4 where the policy takes side grasps only, else 0: "
       "keep all)",
       everyPolicy, nullptr},
      {"astar.inflation_radius_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "obstacles grow by this much for the base's A* paths", everyPolicy, nullptr},
      {"ig.march_step_voxels", ParamType::Number, 0.01, false, 8.0, false, "voxels",
       "information gain: ray-marching step through the TSDF", withInformationGain, nullptr},
      {"exec_weight", ParamType::Number, 0.0, false, kUnbounded, false, "",
       "weight of executability against the information gain in a path's utility",
       actPerMoMaOnly, nullptr},
      {"momentum.explore_momentum", ParamType::Number, 0.0, false, kUnbounded, false, "utility",
       "how much better another path must be to switch to it in explore mode", actPerMoMaOnly,
       nullptr},
      {"arm_activation_radius_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "grasps are checked for executability within this distance of the base", actPerMoMaOnly,
       nullptr},
      {"min_gain", ParamType::Number, 0.0, false, kUnbounded, false, "",
       "Breyer: a view must gain at least this much information to be chosen", breyerOnly,
       nullptr},
      {"view_radius_m", ParamType::Number, 0.0, true, kUnbounded, false, "m",
       "Breyer: radius of the circle its candidate views lie on", breyerOnly, nullptr},
      {"grasp_view_radius_m", ParamType::Number, 0.0, true, kUnbounded, false, "m",
       "Breyer: radius of the view circle once a grasp is stable", breyerOnly, nullptr},
      {"grasp_radius_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "the base grasps once within this distance of the target", breyerOrRandom, nullptr},
      {"grasp_mode_min_coverage_rad", ParamType::Number, 0.0, false, kUnbounded, false, "rad",
       "Random: azimuth the views must cover before it grasps", randomOnly, nullptr},
      // Bounds of the server's (serverBounds()): what one episode may cost in memory.
      {"perception.tsdf.resolution", ParamType::Integer, 8.0, false, 128.0, false, "voxels",
       "the target TSDF's voxels per side (memory grows with its cube)", everyPolicy, nullptr},
      {"perception.navigation.size_m", ParamType::Number, 1.0, false, 20.0, false, "m",
       "side of the square navigation map", everyPolicy, nullptr},
      {"perception.navigation.cell_m", ParamType::Number, 0.04, false, 1.0, false, "m",
       "navigation map cell", everyPolicy, nullptr},
      {"perception.navigation.voxel_z_m", ParamType::Number, 0.02, false, 1.0, false, "m",
       "height of the navigation map's obstacle voxels", everyPolicy, nullptr},
      {"goals.num_goals", ParamType::Integer, 1.0, false, 72.0, false, "goals",
       "candidate base goals around the target per step", everyPolicy, nullptr},
  };
  return table;
}

// The judge's parameters with a bound of their own (the friction coefficients' bounds depend on
// each other, 0 <= dynamic_friction <= static_friction: GraspJudgeConfig::validate() checks them).
const std::vector<Parameter>& judgeParameters() {
  const auto judge = [](const std::string&) { return true; };
  static const std::vector<Parameter> table{
      {"collision_margin_m", ParamType::Number, 0.0, true, kUnbounded, false, "m",
       "Bullet's collision margin", judge, nullptr},
      {"finger_force_n", ParamType::Number, 0.0, true, kUnbounded, false, "N",
       "closing force per finger (the PAL gripper's effort limit: 28 N)", judge, nullptr},
      {"finger_mass_kg", ParamType::Number, 0.0, true, kUnbounded, false, "kg",
       "mass of each finger", judge, nullptr},
      {"finger_close_speed_mps", ParamType::Number, 0.005, false, kUnbounded, false, "m/s",
       "closing speed per finger", judge, nullptr},
      {"close_timeout_s", ParamType::Number, 0.0, true, 10.0, false, "s",
       "the fingers stop closing after this long", judge, nullptr},
      {"close_stall_speed_mps", ParamType::Number, 0.0, true, kUnbounded, false, "m/s",
       "the fingers have stopped when the opening shrinks slower than this ...", judge, nullptr},
      {"close_stall_time_s", ParamType::Number, 0.0, true, 10.0, false, "s",
       "... on average over this long", judge, nullptr},
      {"pre_grasp_offset_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "the approach starts this far back along the grasp's -z", judge, nullptr},
      {"lift_m", ParamType::Number, 0.0, true, 0.5, false, "m",
       "how far the gripper lifts after closing", judge, nullptr},
      {"lift_speed_mps", ParamType::Number, 0.005, false, kUnbounded, false, "m/s",
       "mean lift speed (smoothstep profile)", judge, nullptr},
      {"hold_duration_s", ParamType::Number, 0.0, false, 10.0, false, "s",
       "the gripper holds this long after the lift, so a slow slip shows", judge, nullptr},
      {"success_lift_fraction", ParamType::Number, 0.0, true, 1.0, false, "",
       "physical success: the target rose at least this fraction of lift_m", judge, nullptr},
      {"min_opening_fraction", ParamType::Number, 0.0, false, 1.0, true, "",
       "physical: an opening below this fraction of the gripper's maximum is a miss", judge,
       nullptr},
      {"reference_min_opening_m", ParamType::Number, 0.0, false, kUnbounded, false, "m",
       "reference success: the fingers are open wider than this after the lift", judge, nullptr},
      {"time_step_s", ParamType::Number, 1e-4, false, 0.02, false, "s",
       "physics time step (above 0.02 s the fingers tunnel)", judge, nullptr},
      {"solver_iterations", ParamType::Integer, 1.0, false, 1000.0, false, "",
       "Bullet's constraint solver iterations", judge, nullptr},
      {"gravity_mps2", ParamType::Number, 0.0, true, kUnbounded, false, "m/s^2", "gravity",
       judge, nullptr},
      {"settle_duration_s", ParamType::Number, 0.0, false, 10.0, false, "s",
       "the scene settles this long before the gripper appears", judge, nullptr},
      {"tube_wall_segments", ParamType::Integer, 8.0, false, 256.0, false, "",
       "tubes (the mug) are a ring of this many boxes", judge, nullptr},
  };
  return table;
}

std::vector<const Parameter*> parametersOf(const std::vector<Parameter>& table,
                                           const std::string& policy) {
  std::vector<const Parameter*> out;
  for (const Parameter& p : table)
    if (p.applies_to(policy)) out.push_back(&p);
  return out;
}

json::json_pointer pointerOf(const std::string& dotted) {
  std::string p = "/";
  for (const char ch : dotted) p.push_back(ch == '.' ? '/' : ch);
  return json::json_pointer(p);
}

// The bounds the server sets on what one episode may cost (memory, simulated time), tighter than
// anything the episode itself refuses: a request must not be able to exhaust the machine or keep
// a worker in one grasp for hours (a grasp in progress cannot be stopped). "min" / "max": which
// side is the server's; every other bound is the episode's own.
struct ServerBound {
  const char* path;
  bool min;
  bool max;
};
constexpr ServerBound kServerBounds[] = {
    {"perception.tsdf.resolution", true, true}, {"perception.navigation.size_m", true, true},
    {"perception.navigation.cell_m", true, true}, {"perception.navigation.voxel_z_m", true, true},
    {"goals.num_goals", false, true},           {"finger_close_speed_mps", true, false},
    {"close_timeout_s", false, true},           {"close_stall_time_s", false, true},
    {"lift_m", false, true},                    {"lift_speed_mps", true, false},
    {"hold_duration_s", false, true},           {"time_step_s", true, false},
    {"solver_iterations", false, true},         {"settle_duration_s", false, true},
    {"tube_wall_segments", false, true},
};

const ServerBound* serverBoundOf(const std::string& path) {
  for (const ServerBound& b : kServerBounds)
    if (path == b.path) return &b;
  return nullptr;
}

json describe(const Parameter& p, const json& config) {
  const auto ptr = pointerOf(p.path);
  if (!config.contains(ptr))
    throw std::logic_error(std::string("parameter table: '") + p.path + "' is not in the config");
  const bool integer = p.type == ParamType::Integer;
  const auto bound = [integer](double v) {
    return integer ? json(static_cast<long long>(v)) : json(v);
  };
  json d{{"path", p.path},
         {"type", integer ? "integer" : "number"},
         {"default", config.at(ptr)},
         {"min", bound(p.min)},
         {"min_exclusive", p.min_exclusive},
         {"unit", p.unit},
         {"description", p.description}};
  if (p.max) {
    d["max"] = bound(*p.max);
    d["max_exclusive"] = p.max_exclusive;
  }
  const ServerBound* server = serverBoundOf(p.path);
  d["min_by"] = server && server->min ? "server" : "episode";
  if (p.max) d["max_by"] = server && server->max ? "server" : "episode";
  return d;
}

json describeAll(const std::vector<const Parameter*>& params, const json& config) {
  json out = json::array();
  for (const Parameter* p : params) out.push_back(describe(*p, config));
  return out;
}

std::string rangeText(const Parameter& p) {
  std::string t = p.min_exclusive ? "(" : "[";
  t.append(experiments::shortestDecimal(p.min)).append(", ");
  if (!p.max) return t.append("inf)");
  return t.append(experiments::shortestDecimal(*p.max)).append(p.max_exclusive ? ")" : "]");
}

bool inRange(const Parameter& p, double v) {
  if (!std::isfinite(v)) return false;
  if (p.min_exclusive ? !(v > p.min) : !(v >= p.min)) return false;
  if (p.max && (p.max_exclusive ? !(v < *p.max) : !(v <= *p.max))) return false;
  return true;
}

std::string typeName(const json& v) {
  if (v.is_number_integer()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_boolean()) return "true or false";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array of numbers";
  return "an object";
}

bool sameType(const json& given, const json& default_value) {
  if (default_value.is_number_integer()) return given.is_number_integer();
  if (default_value.is_number()) return given.is_number();
  if (default_value.is_boolean()) return given.is_boolean();
  if (default_value.is_string()) return given.is_string();
  if (default_value.is_array()) {
    if (!given.is_array()) return false;
    for (const json& x : given)
      if (!x.is_number()) return false;
    return true;
  }
  return false;
}

// 400 for a field the configuration does not have, or a value of another JSON type than its
// default's (an integer for an integer, any number for a number, ...).
void checkShape(const json& given, const json& config, const std::string& path) {
  if (!given.is_object())
    throw server::ApiError(400, "bad_request", path + " must be an object", path);
  for (const auto& [key, value] : given.items()) {
    const std::string field = path + "." + key;
    const auto it = config.find(key);
    if (it == config.end())
      throw server::ApiError(400, "bad_request",
                             "unknown field '" + field + "' (GET /api/defaults lists the "
                             "configuration)",
                             field);
    if (it->is_object())
      checkShape(value, *it, field);
    else if (!sameType(value, *it))
      throw server::ApiError(400, "bad_request", field + " must be " + typeName(*it), field);
  }
}

// The table's range check (the shape is checked already).
double readValue(const Parameter& p, const json& v, const std::string& field) {
  const double value = v.get<double>();
  if (!inRange(p, value))
    throw server::ApiError(422, "out_of_range", field + " must be in " + rangeText(p), field);
  return value;
}

// Drops objects left empty, so what overrides nothing is empty.
void pruneEmpty(json& j) {
  for (auto it = j.begin(); it != j.end();) {
    if (it->is_object()) pruneEmpty(*it);
    if (it->is_object() && it->empty())
      it = j.erase(it);
    else
      ++it;
  }
}

// Range-checks the table's parameters in `overrides` (prefix.<path>); moves the sweep's knobs
// out of it into `knobs`.
void applyTable(const std::vector<const Parameter*>& params, const std::string& prefix,
                json& overrides, experiments::PolicyOverrides* knobs) {
  for (const Parameter* p : params) {
    const auto ptr = pointerOf(p->path);
    if (!overrides.contains(ptr)) continue;
    const double value = readValue(*p, overrides.at(ptr), prefix + "." + p->path);
    if (p->apply && knobs) {
      p->apply(*knobs, value);
      overrides.at(ptr.parent_pointer()).erase(ptr.back());
    }
  }
  pruneEmpty(overrides);
}

json criteria() {
  return json::array(
      {{{"name", experiments::toString(experiments::SuccessCriterion::Reference)},
        {"description", "the authors' rule: IK over base yaw and arm at the 0.15 m torso without "
                        "collision checks, arm placed there, fingers closed, 5 cm lift; success "
                        "if the fingers did not close fully"}},
       {{"name", experiments::toString(experiments::SuccessCriterion::Physical)},
        {"description", "what a real robot would see: IK, an OMPL arm plan against the scene, "
                        "the Bullet judge sweeping the gripper along the approach, closing and "
                        "lifting 5 cm; success if the target came along"}}});
}

json detectors() {
  using experiments::GraspDetectorKind;
  return json::array(
      {{{"name", experiments::toString(GraspDetectorKind::Geometric)},
        {"description", "the geometric antipodal detector (params.grasp_detector): grasps whose "
                        "two contact faces the TSDF observed; the default"}},
       {{"name", experiments::toString(GraspDetectorKind::Vgn)},
        {"description", "the learnt VGN network (params.vgn_detector): gripper, q_th and filters "
                        "from params.grasp_detector, weights from vgn_detector.weights (a .vgnw "
                        "file: absolute, under the models folder or the working directory; "
                        "default the shipped one)"},
        {"config", experiments::defaultVgnDetectorJson()}}});
}

// Why each preset exists, in one line (episode_setup.hpp has the details).
const char* presetDescription(experiments::Preset preset) {
  switch (preset) {
    case experiments::Preset::Reference:
      return "the authors' experiment (Tables I-II): baselines on the left arm at the base's own "
             "yaw, no executability check, any grasp in simple and complex scenes";
    case experiments::Preset::Robot:
      return "what serves a real robot: both arms ranked by the reachability map for every "
             "policy, the executability check on, top grasps dropped inside the detector";
  }
  return "";
}

// Each preset with its setup per scene kind.
json presets() {
  json out = json::array();
  for (const std::string& name : experiments::presetNames()) {
    const experiments::Preset preset = experiments::presetFromString(name);
    json setups = json::object();
    for (const std::string& kind : SimSceneSource().kinds())
      setups[kind] = experiments::toJson(experiments::presetSetup(preset, sim::sceneKindFromName(kind)));
    out.push_back({{"name", name}, {"description", presetDescription(preset)}, {"setups", setups}});
  }
  return out;
}

json graspRules() {
  using experiments::GraspRule;
  using experiments::toString;
  return json::array(
      {{{"name", toString(GraspRule::Any)}, {"description", "every approach but from below"}},
       {{"name", toString(GraspRule::SideOnly)},
        {"description", "every policy: no approach more than 45 deg below the horizontal"}},
       {{"name", toString(GraspRule::ActPerMoMaSideOnly)},
        {"description", "the authors' release as shipped: ActPerMoMa side grasps only, the "
                        "baselines any"}}});
}

json baselineArms() {
  using experiments::BaselineArms;
  using experiments::toString;
  return json::array(
      {{{"name", toString(BaselineArms::Reference)},
        {"description", "the authors' baselines: the left arm at every base yaw, the base's own "
                        "first (their IK restarts from random yaws), no reachability map"}},
       {{"name", toString(BaselineArms::Ranked)},
        {"description", "both arms x 16 base yaws ordered by the reachability map, as "
                        "ActPerMoMa"}},
       {{"name", toString(BaselineArms::LocalYaw)},
        {"description", "the left arm at the base's own yaw and the 5 nearest (+-67.5 deg), no "
                        "map: the authors' IK read as a local search (a sensitivity setting)"}}});
}

json defaultSweepPresets() {
  json out = json::array();
  for (const experiments::Preset p : experiments::SweepGrid{}.presets)
    out.push_back(experiments::toString(p));
  return out;
}

// What params may hold: the policy's default configuration and the learnt detector's object.
json paramsShape(const std::string& policy) {
  json shape = experiments::defaultPolicyConfig(policy);
  shape["vgn_detector"] = experiments::defaultVgnDetectorJson();
  return shape;
}

json fixedOf(const std::string& policy) {
  json out = json::array();
  for (const auto& f : experiments::fixedPolicySettings(policy))
    out.push_back({{"path", f.path}, {"reason", f.reason}});
  return out;
}

json bodyOrEmpty(const json& j) { return j.is_null() ? json::object() : j; }

}  // namespace

// A policy's configuration as the server's default episode runs it (its preset, a simple scene).
json serverDefaultConfig(const std::string& policy) {
  experiments::EpisodeSpec spec;
  spec.policy = policy;
  spec.preset = experiments::presetFromString(server::EpisodeRequest{}.preset);
  return experiments::defaultPolicyConfig(spec);
}

json simParameterDefaults() {
  json policies = json::object();
  for (const std::string& name : experiments::policyNames()) {
    json config = serverDefaultConfig(name);
    json params = describeAll(parametersOf(policyParameters(), name), config);
    policies[name] = {{"config", std::move(config)},
                      {"params", std::move(params)},
                      {"fixed", fixedOf(name)}};
  }
  const json judge_config = experiments::judgeConfigJson();
  return {
      {"description",
       "params may set any field of a policy's config and judge any field of the judge's, "
       "nested as there (fields left out keep their default): the listed params within their "
       "range, the rest as the config's own validation allows (422 naming the field); unknown "
       "fields and wrong types are 400, the fixed settings 422"},
      {"policies", std::move(policies)},
      {"criteria", criteria()},
      {"detectors", detectors()},
      {"presets", presets()},
      {"default_sweep_presets", defaultSweepPresets()},
      {"grasp_rules", graspRules()},
      {"baseline_arms", baselineArms()},
      {"judge",
       {{"config", judge_config},
        {"params", describeAll(parametersOf(judgeParameters(), ""), judge_config)},
        {"description", "the simulator's Bullet judge (physical criterion) and the reference "
                        "criterion's opening; the friction coefficients (Coulomb, every contact "
                        "pair) must satisfy 0 <= dynamic_friction <= static_friction, 0 < "
                        "static_friction"}}}};
}

SimOverrides simOverridesFromRequest(const std::string& policy, const json& params,
                                     const json& judge) {
  SimOverrides out;
  out.config.policy = bodyOrEmpty(params);
  checkShape(out.config.policy, paramsShape(policy), "params");
  applyTable(parametersOf(policyParameters(), policy), "params", out.config.policy, &out.knobs);
  out.config.judge = bodyOrEmpty(judge);
  checkShape(out.config.judge, experiments::judgeConfigJson(), "judge");
  applyTable(parametersOf(judgeParameters(), ""), "judge", out.config.judge, nullptr);
  return out;
}

}  // namespace apm::app
