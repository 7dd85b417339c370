#include "apm/app/sim_episode_backend.hpp"

#include <stdexcept>

#include "apm/experiments/episode_json.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_json.hpp"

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

// The object a user's box picks: the one whose bounds hold the box's centre, else the one whose
// bounds' centre is nearest it in the plane within 0.3 m (a box drawn a little off an object).
int pickedObject(const sim::Scene& scene, const core::Aabb& box) {
  const Eigen::Vector3d c = box.center();
  int best = -1;
  double best_d = 0.3;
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
  if (const auto err = experiments::validateEpisodeSpec(spec); !err.empty())
    throw server::ApiError(422, "out_of_range", err, "policy");
  std::optional<core::Aabb> rough;
  if (request.target) {
    const auto& t = *request.target;
    rough = core::Aabb{{t.min_m[0], t.min_m[1], t.min_m[2]}, {t.max_m[0], t.max_m[1], t.max_m[2]}};
    const int picked = pickedObject(scene, *rough);
    if (picked < 0)
      throw server::ApiError(422, "out_of_range",
                             "target: no object within 0.3 m of the box's centre", "target");
    scene.target_index = picked;  // the judge scores the object the user picked
  }
  return std::make_unique<SimEpisodeHandle>(runner()->open(scene, spec, rough));
}

}  // namespace apm::app
