#pragma once
// The server's sweeps ("sweep-N"): queued and run one at a time on their own thread (a sweep
// uses every core it is given), their progress published after every episode (rate and ETA) and
// written to the store at most once a second. A sweep the store says was queued or running when
// the server died is queued again at start and resumes: its stored episodes are skipped.
// Status: queued, running, finished, stopped, error.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "apm/server/server_store.hpp"
#include "apm/server/sweep_backend.hpp"

namespace apm::server {

// Sends a topic's message (the WebSocket hub's publish); text built once. A droppable message may
// be lost to a slow client (a newer one follows); the last one of a sweep is not droppable.
using TopicPublisher =
    std::function<void(const std::string& topic, std::shared_ptr<const std::string> text, bool droppable)>;

struct SweepManagerConfig {
  std::size_t max_queued = 16;     // queued + running; more: 429
  double store_every_s = 1.0;      // progress writes to the database at most this often
  std::shared_ptr<ServerStore> store;  // optional: sweeps survive a restart
  TopicPublisher publish;              // optional: {"type": "sweep", "view": ...} on "sweep:<id>"
};

class SweepManager {
 public:
  SweepManager(std::shared_ptr<const SweepBackend> backend, SweepManagerConfig config = {});
  ~SweepManager();  // stops the running sweep (its finished episodes are stored) and joins
  SweepManager(const SweepManager&) = delete;
  SweepManager& operator=(const SweepManager&) = delete;

  // Plans (backend errors pass through) and queues; returns its view. 429 past max_queued.
  nlohmann::json create(const nlohmann::json& spec);
  // {id, status, spec, progress {planned, skipped, done, failed, completed, fraction,
  // rate_per_min, eta_s, elapsed_s}, error?}; 404 for an unknown id.
  [[nodiscard]] nlohmann::json get(const std::string& id) const;
  [[nodiscard]] nlohmann::json list() const;  // newest first
  // The results so far (any status); 422 for an unknown format.
  [[nodiscard]] std::string results(const std::string& id, const std::string& format) const;
  // Stops it (409 once ended); returns its view.
  nlohmann::json stop(const std::string& id);
  // Stops every queued or running sweep; returns how many.
  std::size_t stopAll();

 private:
  struct Sweep;
  std::shared_ptr<Sweep> find(const std::string& id) const;
  void runnerLoop();
  void runOne(Sweep& s);
  void changed(Sweep& s, bool force_store);

  std::shared_ptr<const SweepBackend> backend_;
  SweepManagerConfig config_;
  mutable std::mutex mutex_;
  std::mutex store_mutex_;  // orders changed()'s view reads with their store writes
  std::condition_variable cv_;
  std::map<std::string, std::shared_ptr<Sweep>> sweeps_;
  std::deque<std::shared_ptr<Sweep>> queue_;
  std::uint64_t next_id_ = 1;
  bool shutting_down_ = false;
  std::thread runner_;
};

// Progress as the API shows it; rate and ETA from this run's episodes only.
[[nodiscard]] nlohmann::json progressJson(const SweepCounts& counts);

}  // namespace apm::server
