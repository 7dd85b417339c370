#include "apm/app/sim_episode_backend.hpp"

#include <stdexcept>
#include <variant>

#include "apm/experiments/episode_json.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_json.hpp"
#include "sim_parameters.hpp"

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

constexpr double kPickRadiusM = 0.3;  // a pick a little off an object still selects it

// The object a user's box picks: the one whose bounds hold the box's centre, else the one whose
// bounds' centre is nearest it in the plane within kPickRadiusM (a box drawn a little off).
int pickedObject(const sim::Scene& scene, const core::Aabb& box) {
  const Eigen::Vector3d c = box.center();
  int best = -1;
  double best_d = kPickRadiusM;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::Aabb b = sim::objectWorldAabb(scene, i);
    if (b.contains(c)) return static_cast<int>(i);
    const double d = (b.center().head<2>() - c.head<2>()).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// The object a user's point picks: the one whose bounds hold it, else the one whose bounds are
// nearest it within kPickRadiusM (a click on the table beside an object).
int pickedObject(const sim::Scene& scene, const Eigen::Vector3d& point) {
  int best = -1;
  double best_d = kPickRadiusM;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::Aabb b = sim::objectWorldAabb(scene, i);
    const Eigen::Vector3d gap = (b.min_m - point).cwiseMax(point - b.max_m).cwiseMax(0.0);
    const double d = gap.norm();
    if (d == 0.0) return static_cast<int>(i);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// The rough box the scene generator would give an object (its bounds grown by the margins in x, y
// and at the top, bottom kept), without the generator's random shift: the user said where it is.
core::Aabb roughBoxAround(const sim::Scene& scene, int object, const sim::SceneGenConfig& gen) {
  const core::Aabb b = sim::objectWorldAabb(scene, static_cast<std::size_t>(object));
  const double mxy = gen.rough_target_margin_xy_m;
  return {b.min_m - Eigen::Vector3d(mxy, mxy, 0.0),
          b.max_m + Eigen::Vector3d(mxy, mxy, gen.rough_target_margin_top_m)};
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
    const int picked = pickedObject(scene, rough);
    if (picked < 0)
      throw server::ApiError(422, "out_of_range",
                             "target: no object within 0.3 m of the box's centre", "target");
    scene.target_index = picked;
    return rough;
  }
  const auto& p = std::get<server::TargetPoint>(target).point_m;
  const int picked = pickedObject(scene, Eigen::Vector3d(p[0], p[1], p[2]));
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
  try {
    spec.criterion = experiments::successCriterionFromString(request.criterion);
  } catch (const std::invalid_argument& e) {
    throw server::ApiError(422, "out_of_range", e.what(), "criterion");
  }
  if (!experiments::isKnownPolicy(spec.policy))
    throw server::ApiError(422, "out_of_range", "unknown policy '" + spec.policy + "'", "policy");
  SimOverrides overrides = simOverridesFromRequest(spec.policy, request.params, request.judge);
  spec.overrides = overrides.knobs;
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
