#include "sim_parameters.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apm/experiments/judge_config_json.hpp"
#include "apm/experiments/number_format.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/server/api_error.hpp"

namespace apm::app {
namespace {

enum class ParamType { Number, Integer };

// One settable parameter. The bounds are the policy factory's (its override checks, which are
// tighter than the policies' own validate()) and the spec validator's.
struct PolicyParameter {
  const char* path;  // dotted, as nested in the policy's config JSON
  ParamType type;
  double min;
  bool min_exclusive;
  std::optional<double> max;  // none: unbounded
  bool max_exclusive;
  const char* unit;
  const char* description;
  bool actpermoma_only;  // the IG weight and momentum exist in ActPerMoMa's config alone
  void (*apply)(experiments::PolicyOverrides&, double);
};

const std::array<PolicyParameter, 4>& policyParameters() {
  static const std::array<PolicyParameter, 4> table{{
      {"perception.stability.quality_threshold", ParamType::Number, 0.0, true, 1.0, true, "",
       "q_th: a grasp counts (detector and stability check) above this quality; the grasp "
       "detector's threshold follows it",
       false, [](experiments::PolicyOverrides& o, double v) { o.quality_threshold = v; }},
      {"perception.stability.window_steps", ParamType::Integer, 1.0, false, 100.0, false, "steps",
       "n_stab: a grasp must stay above q_th for this many consecutive steps",
       false,
       [](experiments::PolicyOverrides& o, double v) { o.stable_window = static_cast<int>(v); }},
      {"ig_weight", ParamType::Number, 0.0, false, std::nullopt, false, "",
       "w_IG: weight of the information gain against executability in a path's utility", true,
       [](experiments::PolicyOverrides& o, double v) { o.ig_weight = v; }},
      {"momentum.grasp_mode_momentum", ParamType::Number, 0.0, false, std::nullopt, false,
       "utility",
       "how much better another path must be to switch to it in grasp mode; explore mode uses "
       "half of it (the reference's gain weight 0.5)",
       true, [](experiments::PolicyOverrides& o, double v) { o.momentum = v; }},
  }};
  return table;
}

bool isActPerMoMa(const std::string& policy) { return policy.rfind("actpermoma", 0) == 0; }

std::vector<const PolicyParameter*> parametersOf(const std::string& policy) {
  std::vector<const PolicyParameter*> out;
  for (const PolicyParameter& p : policyParameters())
    if (!p.actpermoma_only || isActPerMoMa(policy)) out.push_back(&p);
  return out;
}

// The policy's config struct with its in-class defaults, as its config JSON.
nlohmann::json defaultConfigJson(const std::string& policy) {
  if (policy == "naive") return io::toJson(core::NaivePolicyConfig{});
  if (policy == "random") return io::toJson(core::RandomPolicyConfig{});
  if (policy == "breyer") return io::toJson(core::BreyerPolicyConfig{});
  if (isActPerMoMa(policy)) return io::toJson(core::ActPerMoMaConfig{});
  throw std::logic_error("defaultConfigJson: no config for policy '" + policy + "'");
}

nlohmann::json::json_pointer pointerOf(const std::string& dotted) {
  std::string p = "/" + dotted;
  for (char& ch : p)
    if (ch == '.') ch = '/';
  return nlohmann::json::json_pointer(p);
}

nlohmann::json describe(const PolicyParameter& p, const nlohmann::json& config) {
  const auto ptr = pointerOf(p.path);
  if (!config.contains(ptr))
    throw std::logic_error(std::string("parameter table: '") + p.path + "' is not in the config");
  const bool integer = p.type == ParamType::Integer;
  const auto bound = [integer](double v) {
    return integer ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v);
  };
  nlohmann::json d{{"path", p.path},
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
  return d;
}

std::string rangeText(const PolicyParameter& p) {
  std::string t = p.min_exclusive ? "(" : "[";
  t.append(experiments::shortestDecimal(p.min)).append(", ");
  if (!p.max) return t.append("inf)");
  return t.append(experiments::shortestDecimal(*p.max)).append(p.max_exclusive ? ")" : "]");
}

bool inRange(const PolicyParameter& p, double v) {
  if (!std::isfinite(v)) return false;
  if (p.min_exclusive ? !(v > p.min) : !(v >= p.min)) return false;
  if (p.max && (p.max_exclusive ? !(v < *p.max) : !(v <= *p.max))) return false;
  return true;
}

// Every leaf of a nested override object, by dotted path; an empty object has none.
void leaves(const nlohmann::json& j, const std::string& prefix,
            std::vector<std::pair<std::string, const nlohmann::json*>>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object())
      leaves(value, path, out);
    else
      out.emplace_back(path, &value);
  }
}

double readValue(const PolicyParameter& p, const nlohmann::json& v, const std::string& field) {
  if (p.type == ParamType::Integer && !v.is_number_integer())
    throw server::ApiError(400, "bad_request", field + " must be an integer", field);
  if (!v.is_number()) throw server::ApiError(400, "bad_request", field + " must be a number", field);
  const double value = v.get<double>();
  if (!inRange(p, value))
    throw server::ApiError(422, "out_of_range", field + " must be in " + rangeText(p), field);
  return value;
}

nlohmann::json criteria() {
  return nlohmann::json::array(
      {{{"name", experiments::toString(experiments::SuccessCriterion::Reference)},
        {"description", "the authors' rule: IK over base yaw and arm at the 0.15 m torso without "
                        "collision checks, arm placed there, fingers closed, 5 cm lift; success "
                        "if the fingers did not close fully"}},
       {{"name", experiments::toString(experiments::SuccessCriterion::Physical)},
        {"description", "what a real robot would see: IK, an OMPL arm plan against the scene, "
                        "the Bullet judge sweeping the gripper along the approach, closing and "
                        "lifting 5 cm; success if the target came along"}}});
}

}  // namespace

nlohmann::json simParameterDefaults() {
  nlohmann::json policies = nlohmann::json::object();
  for (const std::string& name : experiments::policyNames()) {
    const nlohmann::json config = defaultConfigJson(name);
    nlohmann::json params = nlohmann::json::array();
    for (const PolicyParameter* p : parametersOf(name)) params.push_back(describe(*p, config));
    policies[name] = {{"params", std::move(params)}};
  }
  return {{"policies", std::move(policies)},
          {"criteria", criteria()},
          {"judge",
           {{"params", nlohmann::json::array()},
            {"description", "the simulator's judge runs every episode with this configuration; "
                            "none of it is settable per episode"},
            {"config", experiments::judgeConfigJson()}}}};
}

experiments::PolicyOverrides policyOverridesFromParams(const std::string& policy,
                                                       const nlohmann::json& params) {
  if (!params.is_object())
    throw server::ApiError(400, "bad_request", "params must be an object", "params");
  std::vector<std::pair<std::string, const nlohmann::json*>> given;
  leaves(params, "", given);
  const auto known = parametersOf(policy);
  experiments::PolicyOverrides overrides;
  for (const auto& [path, value] : given) {
    const std::string field = "params." + path;
    const PolicyParameter* p = nullptr;
    for (const PolicyParameter* k : known)
      if (path == k->path) p = k;
    if (!p)
      throw server::ApiError(400, "bad_request",
                             "unknown field '" + field + "' for policy '" + policy +
                                 "' (GET /api/defaults lists the parameters)",
                             field);
    p->apply(overrides, readValue(*p, *value, field));
  }
  return overrides;
}

void checkJudgeParams(const nlohmann::json& judge) {
  if (!judge.is_object())
    throw server::ApiError(400, "bad_request", "judge must be an object", "judge");
  std::vector<std::pair<std::string, const nlohmann::json*>> given;
  leaves(judge, "", given);
  if (given.empty()) return;
  std::vector<std::pair<std::string, const nlohmann::json*>> fixed;
  const nlohmann::json config = experiments::judgeConfigJson();
  leaves(config, "", fixed);
  std::set<std::string> fixed_paths;
  for (const auto& f : fixed) fixed_paths.insert(f.first);
  const std::string field = "judge." + given.front().first;
  if (fixed_paths.count(given.front().first))
    throw server::ApiError(422, "out_of_range",
                           field + " is fixed in the simulator's judge (not settable per episode)",
                           field);
  throw server::ApiError(400, "bad_request", "unknown field '" + field + "'", field);
}

}  // namespace apm::app
