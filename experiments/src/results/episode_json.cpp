#include "apm/experiments/episode_json.hpp"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>

namespace apm::experiments {
namespace {

using nlohmann::json;

// A small strict reader (apm_results does not link apm_io, whose FieldReader throws a different
// exception type): every error names "<context>.<field>".
class Fields {
 public:
  Fields(const json& j, std::string context, std::initializer_list<const char*> known)
      : j_(j), ctx_(std::move(context)) {
    if (!j_.is_object())
      throw std::invalid_argument(ctx_ + ": expected a JSON object, got " + j_.type_name());
    for (const auto& [key, value] : j_.items()) {
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) fail(key, "unknown field");
    }
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(ctx_ + "." + key + ": " + what);
  }
  std::string path(const std::string& key) const { return ctx_ + "." + key; }
  const json* optional(const char* key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& required(const char* key) const {
    if (const json* v = optional(key)) return *v;
    fail(key, "missing field");
  }
  double number(const char* key, const json& v) const {
    if (!v.is_number()) fail(key, std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  }
  int integer(const char* key, const json& v) const {
    if (!v.is_number_integer()) fail(key, std::string("expected an integer, got ") + v.dump());
    if (v.is_number_unsigned() && v.get<std::uint64_t>() >
                                      static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      fail(key, "out of range");
    const auto x = v.get<std::int64_t>();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(key, "out of range");
    return static_cast<int>(x);
  }
  std::uint64_t unsignedInteger(const char* key, const json& v) const {
    // A parsed "7" is number_unsigned; a json built in code from an int is number_integer.
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer() && v.get<std::int64_t>() >= 0)
      return static_cast<std::uint64_t>(v.get<std::int64_t>());
    fail(key, "expected a non-negative integer, got " + v.dump());
  }
  std::string string(const char* key, const json& v) const {
    if (!v.is_string()) fail(key, std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }

 private:
  const json& j_;
  std::string ctx_;
};

}  // namespace

json toJson(const PolicyOverrides& o) {
  json j = json::object();
  if (o.quality_threshold) j["quality_threshold"] = *o.quality_threshold;
  if (o.stable_window) j["stable_window"] = *o.stable_window;
  if (o.ig_weight) j["ig_weight"] = *o.ig_weight;
  if (o.momentum) j["momentum"] = *o.momentum;
  return j;
}

json toJson(const EpisodeSpec& s) {
  if (std::string err = validateEpisodeSpec(s); !err.empty())
    throw std::invalid_argument("toJson(EpisodeSpec): " + err);
  return json{{"policy", s.policy},
              {"scene_kind", sim::sceneKindName(s.scene_kind)},
              {"seed", s.seed},
              {"overrides", toJson(s.overrides)},
              {"criterion", toString(s.criterion)}};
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
  const Fields f(j, context, {"quality_threshold", "stable_window", "ig_weight", "momentum"});
  PolicyOverrides o;
  if (const json* v = f.optional("quality_threshold"))
    o.quality_threshold = f.number("quality_threshold", *v);
  if (const json* v = f.optional("stable_window")) o.stable_window = f.integer("stable_window", *v);
  if (const json* v = f.optional("ig_weight")) o.ig_weight = f.number("ig_weight", *v);
  if (const json* v = f.optional("momentum")) o.momentum = f.number("momentum", *v);
  return o;
}

EpisodeSpec episodeSpecFromJson(const json& j, const std::string& context) {
  const Fields f(j, context, {"policy", "scene_kind", "seed", "overrides", "criterion"});
  EpisodeSpec s;
  s.policy = f.string("policy", f.required("policy"));
  if (!isKnownPolicy(s.policy)) f.fail("policy", "unknown policy '" + s.policy + "'");
  const std::string kind = f.string("scene_kind", f.required("scene_kind"));
  try {
    s.scene_kind = sim::sceneKindFromName(kind);
  } catch (const std::invalid_argument&) {
    f.fail("scene_kind", "unknown scene kind '" + kind + "' (known: simple, complex, complex_hard)");
  }
  s.seed = f.unsignedInteger("seed", f.required("seed"));
  if (const json* v = f.optional("overrides"))
    s.overrides = policyOverridesFromJson(*v, f.path("overrides"));
  if (const json* v = f.optional("criterion")) {
    try {
      s.criterion = successCriterionFromString(f.string("criterion", *v));
    } catch (const std::invalid_argument& e) {
      f.fail("criterion", e.what());
    }
  }
  if (std::string err = validateEpisodeSpec(s); !err.empty())
    throw std::invalid_argument(context + "." + err);
  return s;
}

GraspAttempt graspAttemptFromJson(const json& j, const std::string& context) {
  const Fields f(j, context, {"step", "quality", "reference", "reference_detail", "physical",
                              "physical_detail"});
  GraspAttempt a;
  a.step = f.integer("step", f.required("step"));
  a.quality = f.number("quality", f.required("quality"));
  for (const auto& [key, out] : {std::pair{"reference", &a.reference},
                                 std::pair{"physical", &a.physical}}) {
    try {
      *out = episodeOutcomeFromString(f.string(key, f.required(key)));
    } catch (const std::invalid_argument& e) {
      f.fail(key, e.what());
    }
  }
  a.reference_detail = f.string("reference_detail", f.required("reference_detail"));
  a.physical_detail = f.string("physical_detail", f.required("physical_detail"));
  return a;
}

std::vector<GraspAttempt> graspAttemptsFromJson(const json& j, const std::string& context) {
  if (!j.is_array())
    throw std::invalid_argument(context + ": expected an array, got " + j.type_name());
  std::vector<GraspAttempt> out;
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(graspAttemptFromJson(j[i], context + "[" + std::to_string(i) + "]"));
  return out;
}

EpisodeResult episodeResultFromJson(const json& j, const std::string& context) {
  const Fields f(j, context,
                 {"spec", "outcome", "detail", "views", "base_distance_m", "steps", "attempts",
                  "plan_ms_mean", "plan_ms_max", "wall_s", "config_json"});
  EpisodeResult r;
  r.spec = episodeSpecFromJson(f.required("spec"), f.path("spec"));
  const std::string outcome = f.string("outcome", f.required("outcome"));
  try {
    r.outcome = episodeOutcomeFromString(outcome);
  } catch (const std::invalid_argument& e) {
    f.fail("outcome", e.what());
  }
  r.detail = f.string("detail", f.required("detail"));
  r.views = f.integer("views", f.required("views"));
  r.base_distance_m = f.number("base_distance_m", f.required("base_distance_m"));
  r.steps = f.integer("steps", f.required("steps"));
  r.attempts = graspAttemptsFromJson(f.required("attempts"), f.path("attempts"));
  r.plan_ms_mean = f.number("plan_ms_mean", f.required("plan_ms_mean"));
  r.plan_ms_max = f.number("plan_ms_max", f.required("plan_ms_max"));
  r.wall_s = f.number("wall_s", f.required("wall_s"));
  r.config_json = f.string("config_json", f.required("config_json"));
  if (std::string err = validateEpisodeResult(r); !err.empty())
    throw std::invalid_argument(context + "." + err);
  return r;
}

}  // namespace apm::experiments
