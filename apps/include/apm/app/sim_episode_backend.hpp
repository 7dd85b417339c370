#pragma once
// The server's episodes in the internal simulator: the episode loop over the simulated robot
// port (EpisodeRunner::open), its records and snapshots as the episode log's JSON.
#include <functional>
#include <memory>
#include <mutex>

#include "apm/core/aabb.hpp"
#include "apm/experiments/episode_runner.hpp"
#include "apm/server/episode_backend.hpp"

namespace apm::app {

class SimEpisodeBackend final : public server::EpisodeBackend {
 public:
  // The runner is made on the first episode (loading, or building, the reachability map), so a
  // server that only serves scenes never waits for it.
  using RunnerFactory = std::function<std::shared_ptr<const experiments::EpisodeRunner>()>;
  explicit SimEpisodeBackend(RunnerFactory make_runner);

  [[nodiscard]] std::vector<std::string> policies() const override;
  // Every policy's full configuration, its parameters with their ranges and its fixed settings,
  // the criteria and the judge's configuration and parameters (sim_parameters.hpp); needs no
  // runner.
  [[nodiscard]] nlohmann::json defaults() const override;
  // 422 naming "scene" for a scene that does not parse, "policy" / "criterion" for unknown ones,
  // "params.<path>" / "judge.<path>" for an override out of range or fixed (400 for an unknown
  // one or a wrong type),
  // "target" / "target.point_m" for a pick on no object.
  [[nodiscard]] std::unique_ptr<server::EpisodeHandle> open(
      const server::EpisodeRequest& request) const override;

 private:
  core::Aabb userRoughTarget(const server::UserTarget& target, sim::Scene& scene) const;
  std::shared_ptr<const experiments::EpisodeRunner> runner() const;
  RunnerFactory make_runner_;
  mutable std::once_flag once_;
  mutable std::shared_ptr<const experiments::EpisodeRunner> runner_;
};

}  // namespace apm::app
