#pragma once
// The server's sweeps in the internal simulator: the experiments' sweep (thread pool, resume by
// skipping stored episodes) into a results database, the same file format actpermoma-sweep
// writes, so `actpermoma-sweep report --db` reads what the server ran.
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>

#include "apm/experiments/episode_runner.hpp"
#include "apm/experiments/result_store.hpp"
#include "apm/experiments/sweep.hpp"
#include "apm/server/sweep_backend.hpp"

namespace apm::app {

class SimSweepBackend final : public server::SweepBackend {
 public:
  using RunnerFactory = std::function<std::shared_ptr<const experiments::EpisodeRunner>()>;
  // Opens (or creates) the results database now, so a broken file fails at start naming its
  // path. The runner is made with the first sweep.
  SimSweepBackend(const std::filesystem::path& results_db, RunnerFactory make_runner,
                  unsigned default_threads = experiments::defaultSweepThreads());

  [[nodiscard]] nlohmann::json plan(const nlohmann::json& spec) const override;
  server::SweepCounts run(const nlohmann::json& planned_spec, std::atomic<bool>& stop,
                          const std::function<void(const server::SweepCounts&)>& on_progress) const override;
  [[nodiscard]] std::string results(const nlohmann::json& planned_spec,
                                    const std::string& format) const override;

  [[nodiscard]] const experiments::ResultStore& store() const { return *store_; }

 private:
  std::shared_ptr<const experiments::EpisodeRunner> runner() const;
  std::unique_ptr<experiments::ResultStore> store_;
  RunnerFactory make_runner_;
  unsigned default_threads_;
  mutable std::once_flag once_;
  mutable std::shared_ptr<const experiments::EpisodeRunner> runner_;
};

// {policies, scene_kinds, episodes, seed_start?, criteria?, detectors? ("geometric", "vgn"),
// presets? ("reference", "robot"; default reference), overrides?, threads?} as a grid;
// ApiError 400 / 422 naming the field. `threads` is returned separately.
[[nodiscard]] experiments::SweepGrid sweepGridFromJson(const nlohmann::json& spec, unsigned& threads,
                                                       unsigned default_threads);

}  // namespace apm::app
