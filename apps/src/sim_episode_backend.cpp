#include "apm/app/sim_episode_backend.hpp"

#include <stdexcept>
#include <string>
#include <variant>

#include "apm/experiments/episode_json.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_json.hpp"
#include "sim_parameters.hpp"
#include "user_target.hpp"

namespace apm::app {
namespace {

class SimEpisodeHandle final : public server::EpisodeHandle {
 public:
  explicit SimEpisodeHandle(std::unique_ptr<experiments::EpisodeSession> session)
      : session_(std::move(session)) {}
  bool step() override {
    core::StepSnapshot snap;
    const bool stepped = session_->step(&snap);
    if (stepped) last_ = io::toJson(snap);
    return stepped;
  }
  void stop() override { session_->stop(); }
  bool finished() const override { return session_->finished(); }
  bool stoppedByUser() const override { return session_->stoppedByUser(); }
  nlohmann::json result() const override { return experiments::toJson(session_->result()); }
  nlohmann::json lastSnapshot() const override { return last_; }

 private:
  std::unique_ptr<experiments::EpisodeSession> session_;
  nlohmann::json last_;
};

// A request's name read by fromString; an unknown one is 422 naming `field`.
template <class T>
T named(const std::string& name, const char* field, T (*fromString)(const std::string&)) {
  try {
    return fromString(name);
  } catch (const std::invalid_argument& e) {
    throw server::ApiError(422, "out_of_range", e.what(), field);
  }
}

// The request's preset and its setup's overrides (episode_setup.hpp) on the spec.
void applySetup(const server::EpisodeRequest& request, experiments::EpisodeSpec& spec) {
  namespace ex = experiments;
  spec.preset = named(request.preset, "preset", ex::presetFromString);
  if (request.grasp_rule)
    spec.overrides.grasp_rule = named(*request.grasp_rule, "grasp_rule", ex::graspRuleFromString);
  if (request.baseline_arms)
    spec.overrides.baseline_arms =
        named(*request.baseline_arms, "baseline_arms", ex::baselineArmsFromString);
  spec.overrides.exec_check = request.exec_check;
}

}  // namespace

SimEpisodeBackend::SimEpisodeBackend(RunnerFactory make_runner)
    : make_runner_(std::move(make_runner)) {
  if (!make_runner_) throw std::invalid_argument("SimEpisodeBackend: no runner factory");
}

std::vector<std::string> SimEpisodeBackend::policies() const { return experiments::policyNames(); }

std::shared_ptr<const experiments::EpisodeRunner> SimEpisodeBackend::runner() const {
  std::call_once(once_, [this] { runner_ = make_runner_(); });
  return runner_;
}

nlohmann::json SimEpisodeBackend::defaults() const { return simParameterDefaults(); }

// The user's pick as the rough target; the object it covers becomes the judged target.
core::Aabb SimEpisodeBackend::userRoughTarget(const server::UserTarget& target,
                                              sim::Scene& scene) const {
  if (const auto* box = std::get_if<server::TargetBox>(&target)) {
    const core::Aabb rough{{box->min_m[0], box->min_m[1], box->min_m[2]},
                           {box->max_m[0], box->max_m[1], box->max_m[2]}};
    const int picked = objectPickedBy(scene, rough);
    if (picked < 0)
      throw server::ApiError(422, "out_of_range",
                             "target: no object within 0.3 m of the box's centre", "target");
    scene.target_index = picked;
    return rough;
  }
  const auto& p = std::get<server::TargetPoint>(target).point_m;
  const int picked = objectPickedBy(scene, Eigen::Vector3d(p[0], p[1], p[2]));
  if (picked < 0)
    throw server::ApiError(422, "out_of_range", "target.point_m: no object within 0.3 m of the point",
                           "target.point_m");
  scene.target_index = picked;
  return roughBoxAround(scene, picked, runner()->config().scene);
}

std::unique_ptr<server::EpisodeHandle> SimEpisodeBackend::open(
    const server::EpisodeRequest& request) const {
  sim::Scene scene;
  try {
    scene = sim::sceneFromJson(request.scene);
  } catch (const std::invalid_argument& e) {
    throw server::ApiError(422, "out_of_range", e.what(), "scene");
  }
  experiments::EpisodeSpec spec;
  spec.policy = request.policy;
  spec.scene_kind = scene.kind;
  spec.seed = request.seed;
  spec.criterion = named(request.criterion, "criterion", experiments::successCriterionFromString);
  if (!experiments::isKnownPolicy(spec.policy))
    throw server::ApiError(422, "out_of_range", "unknown policy '" + spec.policy + "'", "policy");
  SimOverrides overrides = simOverridesFromRequest(spec.policy, request.params, request.judge);
  spec.overrides = overrides.knobs;
  applySetup(request, spec);
  if (const auto err = experiments::validateEpisodeSpec(spec); !err.empty())
    throw server::ApiError(422, "out_of_range", err, "params");
  std::optional<core::Aabb> rough;
  if (request.target) rough = userRoughTarget(*request.target, scene);
  try {
    return std::make_unique<SimEpisodeHandle>(runner()->open(scene, spec, rough, overrides.config));
  } catch (const experiments::OverrideError& e) {
    // Fixed settings and what the configs' validation refuses.
    throw server::ApiError(422, "out_of_range", e.what(), e.field());
  } catch (const std::invalid_argument& e) {
    // The table's ranges are the factory's; this is a table out of step with it.
    if (spec.overrides == experiments::PolicyOverrides{}) throw;
    throw server::ApiError(422, "out_of_range", e.what(), "params");
  }
}

}  // namespace apm::app
