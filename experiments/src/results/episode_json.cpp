#include "apm/experiments/episode_json.hpp"

#include <stdexcept>

#include "apm/json/field_reader.hpp"

namespace apm::experiments {
namespace {

using nlohmann::json;

using apm::json::ErrorKind;
using apm::json::FieldReader;
using apm::json::Value;

// A name read through one of the *FromString functions, whose message says what is known.
template <class T>
T named(const Value& v, T (*fromString)(const std::string&)) {
  const std::string& name = v.string();  // outside the try: its error is already named
  try {
    return fromString(name);
  } catch (const std::invalid_argument& e) {
    v.fail(ErrorKind::OutOfRange, e.what());
  }
}

sim::SceneKind readSceneKind(const Value& v) {
  const std::string& name = v.string();
  try {
    return sim::sceneKindFromName(name);
  } catch (const std::invalid_argument&) {
    v.fail(ErrorKind::OutOfRange,
           "unknown scene kind '" + name + "' (known: simple, complex, complex_hard, complex_occluded)");
  }
}

GraspAttempt readAttempt(FieldReader r) {
  r.only({"step", "quality", "reference", "reference_detail", "physical", "physical_detail"});
  GraspAttempt a;
  a.step = r.required("step").int32();
  a.quality = r.required("quality").number();
  a.reference = named(r.required("reference"), episodeOutcomeFromString);
  a.physical = named(r.required("physical"), episodeOutcomeFromString);
  a.reference_detail = r.required("reference_detail").string();
  a.physical_detail = r.required("physical_detail").string();
  return a;
}

}  // namespace

json toJson(const PolicyOverrides& o) {
  json j = json::object();
  if (o.quality_threshold) j["quality_threshold"] = *o.quality_threshold;
  if (o.stable_window) j["stable_window"] = *o.stable_window;
  if (o.ig_weight) j["ig_weight"] = *o.ig_weight;
  if (o.momentum) j["momentum"] = *o.momentum;
  if (o.max_views) j["max_views"] = *o.max_views;
  if (o.grasp_rule) j["grasp_rule"] = toString(*o.grasp_rule);
  if (o.baseline_arms) j["baseline_arms"] = toString(*o.baseline_arms);
  if (o.exec_check) j["exec_check"] = *o.exec_check;
  if (o.grasp_choice) j["grasp_choice"] = toString(*o.grasp_choice);
  if (o.table_check) j["table_check"] = *o.table_check;
  return j;
}

json toJson(const EpisodeSetup& s) {
  return json{{"grasp_rule", toString(s.grasp_rule)},
              {"baseline_arms", toString(s.baseline_arms)},
              {"exec_check", s.exec_check},
              {"grasp_choice", toString(s.grasp_choice)},
              {"table_check", s.table_check},
              {"max_views", s.max_views},
              {"top_grasps_dropped_in_detector", s.top_grasps_dropped_in_detector},
              {"vgn_reference_postprocess", s.vgn_reference_postprocess}};
}

json toJson(const EpisodeSpec& s) {
  if (std::string err = validateEpisodeSpec(s); !err.empty())
    throw std::invalid_argument("toJson(EpisodeSpec): " + err);
  return json{{"policy", s.policy},
              {"scene_kind", sim::sceneKindName(s.scene_kind)},
              {"seed", s.seed},
              {"overrides", toJson(s.overrides)},
              {"criterion", toString(s.criterion)},
              {"detector", toString(s.detector)},
              {"preset", toString(s.preset)}};
}

json toJson(const GraspAttempt& a) {
  return json{{"step", a.step},
              {"quality", a.quality},
              {"reference", toString(a.reference)},
              {"reference_detail", a.reference_detail},
              {"physical", toString(a.physical)},
              {"physical_detail", a.physical_detail}};
}

json toJson(const std::vector<GraspAttempt>& attempts) {
  json j = json::array();
  for (const GraspAttempt& a : attempts) j.push_back(toJson(a));
  return j;
}

json toJson(const EpisodeResult& r) {
  if (std::string err = validateEpisodeResult(r); !err.empty())
    throw std::invalid_argument("toJson(EpisodeResult): " + err);
  return json{{"spec", toJson(r.spec)},
              {"outcome", toString(r.outcome)},
              {"detail", r.detail},
              {"views", r.views},
              {"base_distance_m", r.base_distance_m},
              {"steps", r.steps},
              {"attempts", toJson(r.attempts)},
              {"plan_ms_mean", r.plan_ms_mean},
              {"plan_ms_max", r.plan_ms_max},
              {"wall_s", r.wall_s},
              {"config_json", r.config_json}};
}

PolicyOverrides policyOverridesFromJson(const json& j, const std::string& context) {
  FieldReader r(j, context);
  r.only({"quality_threshold", "stable_window", "ig_weight", "momentum", "max_views", "grasp_rule",
          "baseline_arms", "exec_check", "grasp_choice", "table_check"});
  PolicyOverrides o;
  if (const auto v = r.optional("quality_threshold")) o.quality_threshold = v->number();
  if (const auto v = r.optional("stable_window")) o.stable_window = v->int32();
  if (const auto v = r.optional("ig_weight")) o.ig_weight = v->number();
  if (const auto v = r.optional("momentum")) o.momentum = v->number();
  if (const auto v = r.optional("max_views")) o.max_views = v->int32();
  if (const auto v = r.optional("grasp_rule")) o.grasp_rule = named(*v, graspRuleFromString);
  if (const auto v = r.optional("baseline_arms")) o.baseline_arms = named(*v, baselineArmsFromString);
  if (const auto v = r.optional("exec_check")) o.exec_check = v->boolean();
  if (const auto v = r.optional("grasp_choice")) o.grasp_choice = named(*v, graspChoiceFromString);
  if (const auto v = r.optional("table_check")) o.table_check = v->boolean();
  return o;
}

EpisodeSpec episodeSpecFromJson(const json& j, const std::string& context) {
  FieldReader r(j, context);
  r.only({"policy", "scene_kind", "seed", "overrides", "criterion", "detector", "preset"});
  EpisodeSpec s;
  const Value policy = r.required("policy");
  s.policy = policy.string();
  if (!isKnownPolicy(s.policy)) policy.fail(ErrorKind::OutOfRange, "unknown policy '" + s.policy + "'");
  s.scene_kind = readSceneKind(r.required("scene_kind"));
  s.seed = r.required("seed").uint64();
  if (const auto v = r.optional("overrides")) s.overrides = policyOverridesFromJson(v->raw(), v->path());
  if (const auto v = r.optional("criterion")) s.criterion = named(*v, successCriterionFromString);
  if (const auto v = r.optional("detector")) s.detector = named(*v, graspDetectorFromString);
  if (const auto v = r.optional("preset")) s.preset = named(*v, presetFromString);
  r.validateAt(validateEpisodeSpec(s));
  return s;
}

std::vector<GraspAttempt> graspAttemptsFromJson(const json& j, const std::string& context) {
  std::vector<GraspAttempt> out;
  for (const Value& a : Value(j, context).elements()) out.push_back(readAttempt(a.object()));
  return out;
}

EpisodeResult episodeResultFromJson(const json& j, const std::string& context) {
  FieldReader r(j, context);
  r.only({"spec", "outcome", "detail", "views", "base_distance_m", "steps", "attempts",
          "plan_ms_mean", "plan_ms_max", "wall_s", "config_json"});
  EpisodeResult res;
  res.spec = episodeSpecFromJson(r.required("spec").raw(), r.path("spec"));
  res.outcome = named(r.required("outcome"), episodeOutcomeFromString);
  res.detail = r.required("detail").string();
  res.views = r.required("views").int32();
  res.base_distance_m = r.required("base_distance_m").number();
  res.steps = r.required("steps").int32();
  res.attempts = graspAttemptsFromJson(r.required("attempts").raw(), r.path("attempts"));
  res.plan_ms_mean = r.required("plan_ms_mean").number();
  res.plan_ms_max = r.required("plan_ms_max").number();
  res.wall_s = r.required("wall_s").number();
  res.config_json = r.required("config_json").string();
  r.validateAt(validateEpisodeResult(res));
  return res;
}

}  // namespace apm::experiments
