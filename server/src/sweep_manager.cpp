#include "apm/server/sweep_manager.hpp"

#include <cmath>
#include <stdexcept>

#include "apm/server/api_error.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

bool isActive(const std::string& status) { return status == "queued" || status == "running"; }

}  // namespace

struct SweepManager::Sweep {
  std::string id;
  nlohmann::json spec;  // planned: every default filled in
  std::atomic<bool> stop{false};
  std::atomic<bool> stopped_by_user{false};  // unlike the server's end: never resumed
  mutable std::mutex mutex;
  std::string status = "queued";
  std::string error;
  SweepCounts counts;
  std::chrono::steady_clock::time_point last_stored{};

  std::string currentStatus() const {
    std::lock_guard lock(mutex);
    return status;
  }
  nlohmann::json view() const {
    std::lock_guard lock(mutex);
    nlohmann::json v{{"id", id}, {"status", status}, {"spec", spec}, {"progress", progressJson(counts)}};
    if (!error.empty()) v["error"] = error;
    return v;
  }
  void set(const std::string& s, const std::string& e = "") {
    std::lock_guard lock(mutex);
    status = s;
    error = e;
  }
};

nlohmann::json progressJson(const SweepCounts& c) {
  const std::size_t completed = c.skipped + c.done + c.failed;
  const std::size_t ran = c.done + c.failed;
  const double rate_per_min = c.elapsed_s > 0.0 ? 60.0 * static_cast<double>(ran) / c.elapsed_s : 0.0;
  nlohmann::json eta = nullptr;  // unknown until an episode of this run has ended
  if (rate_per_min > 0.0)
    eta = 60.0 * static_cast<double>(c.planned > completed ? c.planned - completed : 0) / rate_per_min;
  return {{"planned", c.planned},
          {"skipped", c.skipped},
          {"done", c.done},
          {"failed", c.failed},
          {"completed", completed},
          {"fraction", c.planned > 0 ? static_cast<double>(completed) / static_cast<double>(c.planned) : 1.0},
          {"rate_per_min", rate_per_min},
          {"eta_s", eta},
          {"elapsed_s", c.elapsed_s}};
}

SweepManager::SweepManager(std::shared_ptr<const SweepBackend> backend, SweepManagerConfig config)
    : backend_(std::move(backend)), config_(std::move(config)) {
  if (!backend_) throw std::invalid_argument("SweepManager: no backend");
  if (config_.store) {
    next_id_ = config_.store->lastSweepNumber() + 1;
    for (const StoredSweep& stored : config_.store->sweeps()) {
      auto s = std::make_shared<Sweep>();
      s->id = stored.id;
      s->spec = stored.spec;
      s->status = stored.status;
      s->counts.planned = stored.progress.value("planned", std::size_t{0});
      s->counts.skipped = stored.progress.value("skipped", std::size_t{0});
      s->counts.done = stored.progress.value("done", std::size_t{0});
      s->counts.failed = stored.progress.value("failed", std::size_t{0});
      s->counts.elapsed_s = stored.progress.value("elapsed_s", 0.0);
      sweeps_[s->id] = s;
      // Cut short by the server's death, not by a user: resume (stored episodes are skipped).
      if (isActive(s->status)) {
        s->status = "queued";
        queue_.push_back(s);
      }
    }
  }
  runner_ = std::thread([this] { runnerLoop(); });
}

SweepManager::~SweepManager() {
  {
    std::lock_guard lock(mutex_);
    shutting_down_ = true;
    // Running on at shutdown: the stop flag ends it early; it stays "running" in the database
    // so the next start resumes it.
    for (auto& [id, s] : sweeps_) s->stop = true;
  }
  cv_.notify_all();
  runner_.join();
}

nlohmann::json SweepManager::create(const nlohmann::json& spec) {
  auto s = std::make_shared<Sweep>();
  s->spec = backend_->plan(spec);
  s->counts.planned = s->spec.value("planned", std::size_t{0});
  {
    std::lock_guard lock(mutex_);
    std::size_t active = 0;
    for (const auto& [id, other] : sweeps_) active += isActive(other->currentStatus()) ? 1 : 0;
    if (active >= config_.max_queued)
      throw ApiError(429, "too_many_sweeps",
                     std::to_string(config_.max_queued) + " sweeps are queued or running; stop one or wait");
    s->id = "sweep-" + std::to_string(next_id_++);
    sweeps_[s->id] = s;
    changed(*s, true);
    queue_.push_back(s);
  }
  cv_.notify_one();
  return s->view();
}

std::shared_ptr<SweepManager::Sweep> SweepManager::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = sweeps_.find(id);
  if (it == sweeps_.end()) throw ApiError(404, "not_found", "no sweep '" + id + "'", "id");
  return it->second;
}

nlohmann::json SweepManager::get(const std::string& id) const { return find(id)->view(); }

nlohmann::json SweepManager::list() const {
  std::vector<std::shared_ptr<Sweep>> all;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, s] : sweeps_) all.push_back(s);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return idNumber(a->id, "sweep-") > idNumber(b->id, "sweep-");
  });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : all) out.push_back(s->view());
  return {{"sweeps", out}};
}

std::string SweepManager::results(const std::string& id, const std::string& format) const {
  return backend_->results(find(id)->spec, format);
}

nlohmann::json SweepManager::stop(const std::string& id) {
  const auto s = find(id);
  {
    std::lock_guard lock(s->mutex);
    if (!isActive(s->status))
      throw ApiError(409, "conflict", "sweep '" + id + "' has ended (" + s->status + ")");
    s->stopped_by_user = true;
    s->stop = true;
  }
  {
    // A queued sweep has no runner to notice: it ends here.
    std::lock_guard lock(mutex_);
    if (std::erase(queue_, s) > 0) s->set("stopped");
  }
  // Stored now, so a restart right after the stop does not resume a sweep the runner has not
  // yet seen stopping.
  changed(*s, true);
  return s->view();
}

std::size_t SweepManager::stopAll() {
  std::vector<std::string> ids;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, s] : sweeps_) ids.push_back(id);
  }
  std::size_t stopped = 0;
  for (const std::string& id : ids) {
    try {
      (void)stop(id);
      ++stopped;
    } catch (const ApiError&) {
      // ended
    }
  }
  return stopped;
}

// Publishes every change; writes to the store when forced or a second has passed. A sweep the
// user stopped is stored as stopped while its runner winds down. One writer at a time, each
// with the view it read, so an older view never overwrites a newer one.
void SweepManager::changed(Sweep& s, bool force_store) {
  std::lock_guard store_lock(store_mutex_);
  const nlohmann::json view = s.view();
  if (config_.publish)
    config_.publish("sweep:" + s.id,
                    std::make_shared<const std::string>(dumpJson(nlohmann::json{{"type", "sweep"}, {"view", view}})),
                    /*droppable=*/isActive(view["status"]));
  if (!config_.store) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force_store && now - s.last_stored < std::chrono::duration<double>(config_.store_every_s)) return;
  s.last_stored = now;
  const bool winding_down = s.stopped_by_user && isActive(view["status"]);
  config_.store->putSweep({s.id, winding_down ? "stopped" : view["status"], s.spec, view["progress"]});
}

void SweepManager::runnerLoop() {
  for (;;) {
    std::shared_ptr<Sweep> s;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return shutting_down_ || !queue_.empty(); });
      if (shutting_down_) return;  // queued sweeps stay queued in the store: resumed next start
      s = queue_.front();
      queue_.pop_front();
    }
    runOne(*s);
  }
}

void SweepManager::runOne(Sweep& s) {
  s.set("running");
  changed(s, true);
  try {
    const SweepCounts final = backend_->run(s.spec, s.stop, [&](const SweepCounts& c) {
      {
        std::lock_guard lock(s.mutex);
        s.counts = c;
      }
      changed(s, false);
    });
    {
      std::lock_guard lock(s.mutex);
      s.counts = final;
    }
    bool shutting_down = false;
    {
      std::lock_guard lock(mutex_);
      shutting_down = shutting_down_;
    }
    const bool complete = final.skipped + final.done >= final.planned;
    if (shutting_down && !complete && !s.stopped_by_user) {
      changed(s, true);  // stays "running" in the store: the next start resumes it
      return;
    }
    s.set(s.stop && !complete ? "stopped" : final.failed > 0 ? "error" : "finished",
          final.failed > 0 ? std::to_string(final.failed) + " episodes failed (rerun to retry them)" : "");
  } catch (const std::exception& e) {
    bool shutting_down = false;
    {
      std::lock_guard lock(mutex_);
      shutting_down = shutting_down_;
    }
    // Cut short by the server's end (e.g. while its robot's map still loaded): resumed next start.
    if (!shutting_down) s.set("error", e.what());
  }
  changed(s, true);
}

}  // namespace apm::server
