#pragma once
// The server's episodes: each runs on a worker thread to its end, or, when manual, waits for
// POST .../step. At most max_active episodes are queued, running or paused at once (more: 429);
// a paused one nobody steps for manual_idle_timeout_ms is stopped, so it does not hold its slot
// for ever. Status: queued, running, paused (manual, between steps), finished, stopped, error.
// An ended episode keeps only what its view needs in memory: its planner goes at once, and with
// a database its snapshots too (read back from it when asked for). Thread-safe; a reader never
// waits for a planning step (each episode publishes a copy after every step).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/episode_backend.hpp"
#include "apm/server/episode_listener.hpp"
#include "apm/server/server_store.hpp"

namespace apm::server {

struct EpisodeManagerConfig {
  int workers = 1;              // threads running automatic episodes
  std::size_t max_active = 8;   // queued + running + paused
  // Ended episodes kept in memory, the oldest forgotten first (a database still has them). With
  // a database one costs its view (a few kB); without one its snapshots as well (a 30-step
  // episode's are about 1.6 MB of JSON).
  std::size_t max_kept = 200;
  // A paused (manual) episode not stepped for this long is stopped, its stop_reason saying so.
  int manual_idle_timeout_ms = 600'000;
  // Told of every creation, step, end and removal (the WebSocket hub), after the store.
  std::vector<std::shared_ptr<EpisodeListener>> listeners;
  // Optional database: every episode is written through it, ids continue after a restart, and
  // episodes no longer in memory (forgotten, or from an earlier run) are read back from it.
  std::shared_ptr<ServerStore> store;
};

class EpisodeManager {
 public:
  EpisodeManager(std::shared_ptr<const EpisodeBackend> backend, EpisodeManagerConfig config = {});
  ~EpisodeManager();  // stops every episode and joins the workers
  EpisodeManager(const EpisodeManager&) = delete;
  EpisodeManager& operator=(const EpisodeManager&) = delete;

  // Called once an episode is accepted, before it gets its id: it may store what the episode
  // refers to and add to its labels; a throw refuses the episode after all.
  using Admit = std::function<void(nlohmann::json& labels)>;

  // Opens the episode (backend errors pass through), refuses it with 429 past max_active, admits
  // it, and queues it, or parks it paused when manual. Nothing of a refused one is kept. Returns
  // its view.
  nlohmann::json create(const EpisodeRequest& request, nlohmann::json labels, bool manual,
                        const Admit& admit = {});
  // {id, status, manual, labels, steps, result, last_snapshot}; 404 for an unknown id.
  [[nodiscard]] nlohmann::json get(const std::string& id) const;
  // The same as JSON text, the last snapshot spliced in without being parsed (what GET sends).
  [[nodiscard]] std::string getText(const std::string& id) const;
  // Every step's snapshot so far, as a JSON array's text.
  [[nodiscard]] std::string steps(const std::string& id) const;
  // The request and the snapshots so far; 404 for an unknown id.
  [[nodiscard]] EpisodeLog log(const std::string& id) const;
  // Newest first, without snapshots; status "" = any.
  [[nodiscard]] nlohmann::json list(const EpisodeFilter& filter, std::size_t offset,
                                    std::size_t limit) const;
  // One step of a manual, paused episode (409 otherwise); returns its view.
  nlohmann::json step(const std::string& id);
  // Halts it (409 once ended); returns its view.
  nlohmann::json stop(const std::string& id);
  // Forgets an ended episode (409 while active).
  void remove(const std::string& id);
  // Halts every active episode; returns how many.
  std::size_t stopAll();
  // Whether an episode in memory names this scene (labels.scene_id).
  [[nodiscard]] bool usesScene(const std::string& scene_id) const;

  [[nodiscard]] const EpisodeBackend& backend() const { return *backend_; }

 private:
  struct Episode;
  std::shared_ptr<Episode> find(const std::string& id) const;  // 404 unless in memory
  std::shared_ptr<Episode> findInMemory(const std::string& id) const;
  // In memory or stored: the ended episode's status for a 409; throws 404 when unknown.
  [[noreturn]] void endedConflict(const std::string& id) const;
  void workerLoop();
  void reaperLoop();
  void expireIdle(const std::shared_ptr<Episode>& e);
  void runStep(Episode& e);
  void compact(Episode& e);
  void forgetOldest();
  [[nodiscard]] std::size_t activeCount() const;  // caller holds mutex_
  void notify(const EpisodeEvent& event) const;

  std::shared_ptr<const EpisodeBackend> backend_;
  EpisodeManagerConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  std::condition_variable reaper_cv_;
  std::map<std::string, std::shared_ptr<Episode>> episodes_;
  std::deque<std::string> order_;                  // creation order
  std::deque<std::shared_ptr<Episode>> queue_;      // automatic episodes waiting for a worker
  std::uint64_t next_id_ = 1;
  std::size_t admitting_ = 0;  // accepted, not yet in episodes_: they count as active
  bool shutting_down_ = false;
  std::vector<std::thread> workers_;
  std::thread reaper_;
};

}  // namespace apm::server
