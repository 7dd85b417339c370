#include "apm/app/sim_episode_backend.hpp"

#include <stdexcept>

#include "apm/experiments/episode_json.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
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
  return std::make_unique<SimEpisodeHandle>(runner()->open(scene, spec));
}

}  // namespace apm::app
