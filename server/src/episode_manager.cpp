#include "apm/server/episode_manager.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "apm/server/api_error.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

using Clock = std::chrono::steady_clock;

bool isActive(const std::string& status) {
  return status == "queued" || status == "running" || status == "paused";
}

}  // namespace

struct EpisodeManager::Episode {
  std::string id;
  bool manual = false;
  nlohmann::json labels;
  std::mutex step_mutex;  // one stepper at a time
  // Published after every step, so readers never wait for one.
  mutable std::mutex view_mutex;
  nlohmann::json request;  // toJson(EpisodeRequest); dropped once ended with a database
  std::shared_ptr<EpisodeHandle> handle;  // the planner; dropped once ended
  std::string status;
  std::string error;
  std::string stop_reason;
  nlohmann::json result;
  // Serialised once: compact text is ~5x smaller than the parsed tree, and it is what a reader
  // is sent anyway. The last one is parsed again when a view asks for it.
  std::vector<std::shared_ptr<const std::string>> snapshots;
  std::size_t steps = 0;
  bool in_store_only = false;  // ended and compacted: the database holds its request and steps
  Clock::time_point touched = Clock::now();  // created, or last stepped by hand

  std::string currentStatus() const {
    std::lock_guard lock(view_mutex);
    return status;
  }
  std::shared_ptr<EpisodeHandle> currentHandle() const {
    std::lock_guard lock(view_mutex);
    return handle;
  }
  bool inStoreOnly() const {
    std::lock_guard lock(view_mutex);
    return in_store_only;
  }
  nlohmann::json view(bool with_snapshot) const {
    std::lock_guard lock(view_mutex);
    nlohmann::json v{{"id", id},       {"status", status}, {"manual", manual},
                     {"labels", labels}, {"steps", steps}, {"result", result}};
    if (!error.empty()) v["error"] = error;
    if (!stop_reason.empty()) v["stop_reason"] = stop_reason;
    if (with_snapshot)
      v["last_snapshot"] =
          snapshots.empty() ? nlohmann::json() : nlohmann::json::parse(*snapshots.back());
    return v;
  }
  std::string viewText() const {
    std::shared_ptr<const std::string> last;
    {
      std::lock_guard lock(view_mutex);
      if (!snapshots.empty()) last = snapshots.back();
    }
    return withLastSnapshot(dumpJson(view(false)), last.get());
  }
  // After a step (or a stop): copies what the handle holds and sets the status. Returns the
  // new snapshot's text (null when none was taken).
  std::shared_ptr<const std::string> publish(bool stepped) {
    nlohmann::json r = handle->result();
    auto text = stepped ? std::make_shared<const std::string>(dumpJson(handle->lastSnapshot()))
                        : nullptr;
    std::lock_guard lock(view_mutex);
    result = std::move(r);
    if (stepped) {
      snapshots.push_back(text);
      ++steps;
    }
    if (handle->finished())
      status = handle->stoppedByUser() ? "stopped" : "finished";
    else
      status = manual ? "paused" : "running";
    return text;
  }
  void fail(const std::string& message) {
    std::lock_guard lock(view_mutex);
    status = "error";
    error = message;
  }
  std::size_t stepCount() const {
    std::lock_guard lock(view_mutex);
    return steps;
  }
};

bool EpisodeFilter::matches(const nlohmann::json& view) const {
  const auto is = [&view](const char* object, const char* key, const std::string& want) {
    if (want.empty()) return true;
    const nlohmann::json* v = object ? (view.contains(object) && view[object].is_object() ? &view[object] : nullptr)
                                     : &view;
    return v && v->contains(key) && (*v)[key].is_string() && (*v)[key].get<std::string>() == want;
  };
  return is(nullptr, "status", status) && is("labels", "policy", policy) &&
         is("labels", "scene_kind", scene_kind) && is("result", "outcome", outcome);
}

void EpisodeManager::notify(const EpisodeEvent& event) const {
  for (const auto& listener : config_.listeners) listener->onEpisodeEvent(event);
}

EpisodeManager::EpisodeManager(std::shared_ptr<const EpisodeBackend> backend,
                               EpisodeManagerConfig config)
    : backend_(std::move(backend)), config_(config) {
  if (!backend_) throw std::invalid_argument("EpisodeManager: no backend");
  if (config_.workers < 1) throw std::invalid_argument("EpisodeManager: workers must be >= 1");
  if (config_.manual_idle_timeout_ms < 1)
    throw std::invalid_argument("EpisodeManager: manual_idle_timeout_ms must be >= 1");
  if (config_.store) {
    config_.store->endInterruptedEpisodes();
    next_id_ = config_.store->lastEpisodeNumber() + 1;
    // The database hears of a change before anyone who might ask it about that change.
    config_.listeners.insert(config_.listeners.begin(), config_.store);
  }
  for (int i = 0; i < config_.workers; ++i) workers_.emplace_back([this] { workerLoop(); });
  reaper_ = std::thread([this] { reaperLoop(); });
}

EpisodeManager::~EpisodeManager() {
  stopAll();
  {
    std::lock_guard lock(mutex_);
    shutting_down_ = true;
  }
  work_cv_.notify_all();
  reaper_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
  reaper_.join();
}

std::size_t EpisodeManager::activeCount() const {
  std::size_t active = admitting_;
  for (const auto& [id, other] : episodes_) active += isActive(other->currentStatus()) ? 1 : 0;
  return active;
}

nlohmann::json EpisodeManager::create(const EpisodeRequest& request, nlohmann::json labels,
                                      bool manual, const Admit& admit) {
  auto e = std::make_shared<Episode>();
  e->manual = manual;
  e->request = toJson(request);
  e->handle = backend_->open(request);  // may be slow: outside the lock
  e->status = manual ? "paused" : "queued";
  e->result = e->handle->result();
  {
    std::lock_guard lock(mutex_);
    if (activeCount() >= config_.max_active)
      throw ApiError(429, "too_many_episodes",
                     "the server runs " + std::to_string(config_.max_active) +
                         " episodes already; stop one or wait");
    ++admitting_;  // holds its place while admit() runs outside the lock
  }
  try {
    if (admit) admit(labels);
  } catch (...) {
    std::lock_guard lock(mutex_);
    --admitting_;
    throw;
  }
  e->labels = std::move(labels);
  {
    std::lock_guard lock(mutex_);
    --admitting_;
    e->id = "episode-" + std::to_string(next_id_++);
    episodes_[e->id] = e;
    order_.push_back(e->id);
    // Told before a worker can take a step, so every listener hears Created first.
    notify({EpisodeEvent::Kind::Created, e->id, e->view(false), e->request, nullptr, 0});
    if (!manual) queue_.push_back(e);
    forgetOldest();
  }
  work_cv_.notify_one();
  reaper_cv_.notify_one();
  return e->view(true);
}

std::shared_ptr<EpisodeManager::Episode> EpisodeManager::findInMemory(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = episodes_.find(id);
  return it == episodes_.end() ? nullptr : it->second;
}

std::shared_ptr<EpisodeManager::Episode> EpisodeManager::find(const std::string& id) const {
  auto e = findInMemory(id);
  if (!e) endedConflict(id);
  return e;
}

void EpisodeManager::endedConflict(const std::string& id) const {
  if (config_.store)
    if (const auto view = config_.store->episodeView(id, false))
      throw ApiError(409, "conflict",
                     "episode '" + id + "' has ended (" + view->value("status", "") + ")");
  throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
}

nlohmann::json EpisodeManager::get(const std::string& id) const {
  const auto e = findInMemory(id);
  if (e && !e->inStoreOnly()) return e->view(true);
  if (config_.store)
    if (auto view = config_.store->episodeView(id, true)) return std::move(*view);
  throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
}

std::string EpisodeManager::getText(const std::string& id) const {
  const auto e = findInMemory(id);
  if (e && !e->inStoreOnly()) return e->viewText();
  if (config_.store)
    if (auto text = config_.store->episodeViewText(id)) return std::move(*text);
  throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
}

std::string EpisodeManager::steps(const std::string& id) const {
  const auto e = findInMemory(id);
  if (!e || e->inStoreOnly()) {
    if (config_.store)
      if (auto text = config_.store->episodeSteps(id)) return std::move(*text);
    throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
  }
  std::lock_guard lock(e->view_mutex);
  return snapshotsArray(e->snapshots);
}

EpisodeLog EpisodeManager::log(const std::string& id) const {
  const auto e = findInMemory(id);
  if (!e || e->inStoreOnly()) {
    if (config_.store)
      if (auto stored = config_.store->episodeLog(id)) return std::move(*stored);
    throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
  }
  std::lock_guard lock(e->view_mutex);
  return {e->request, e->result, e->snapshots};
}

nlohmann::json EpisodeManager::list(const EpisodeFilter& filter, std::size_t offset,
                                    std::size_t limit) const {
  // The database holds every episode (the active ones up to their last step).
  if (config_.store) return config_.store->listEpisodes(filter, offset, limit);
  std::vector<std::shared_ptr<Episode>> matching;
  {
    std::lock_guard lock(mutex_);
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
      const auto& e = episodes_.at(*it);
      if (filter.matches(e->view(false))) matching.push_back(e);
    }
  }
  nlohmann::json page = nlohmann::json::array();
  for (std::size_t i = offset; i < matching.size() && page.size() < limit; ++i)
    page.push_back(matching[i]->view(false));
  return {{"total", matching.size()}, {"offset", offset}, {"episodes", page}};
}

// Caller holds e.step_mutex, so the events of one episode leave in order.
void EpisodeManager::runStep(Episode& e) {
  std::shared_ptr<const std::string> snapshot;
  try {
    const bool stepped = e.handle->step();
    snapshot = e.publish(stepped);
  } catch (const std::exception& ex) {
    e.fail(ex.what());
  }
  const nlohmann::json view = e.view(false);
  if (snapshot)
    notify({EpisodeEvent::Kind::Stepped, e.id, view, nullptr, snapshot, e.stepCount() - 1});
  if (isActive(view.at("status").get<std::string>())) return;
  notify({EpisodeEvent::Kind::Ended, e.id, view, nullptr, nullptr, 0});
  compact(e);
}

// Caller holds e.step_mutex; the episode has ended and its listeners know. Its planner goes;
// with a database that has every step, its request, result and snapshots go too.
void EpisodeManager::compact(Episode& e) {
  std::shared_ptr<EpisodeHandle> handle;  // released outside the lock: it may take a while
  bool stored = false;
  if (config_.store) {
    const auto view = config_.store->episodeView(e.id, false);
    stored = view && view->value("steps", std::size_t{0}) == e.stepCount() &&
             !isActive(view->value("status", ""));
  }
  std::lock_guard lock(e.view_mutex);
  handle = std::move(e.handle);
  if (!stored) return;
  e.in_store_only = true;
  e.request = nlohmann::json();
  e.result = nlohmann::json();
  std::vector<std::shared_ptr<const std::string>>().swap(e.snapshots);
}

nlohmann::json EpisodeManager::step(const std::string& id) {
  const auto e = find(id);
  if (!e->manual) throw ApiError(409, "conflict", "episode '" + id + "' is not manual");
  std::unique_lock step_lock(e->step_mutex, std::try_to_lock);
  if (!step_lock.owns_lock())
    throw ApiError(409, "conflict", "episode '" + id + "' is taking a step already");
  if (e->currentStatus() != "paused")
    throw ApiError(409, "conflict", "episode '" + id + "' has ended (" + e->currentStatus() + ")");
  {
    std::lock_guard lock(e->view_mutex);
    e->status = "running";
  }
  runStep(*e);
  {
    std::lock_guard lock(e->view_mutex);
    e->touched = Clock::now();
  }
  reaper_cv_.notify_one();
  return get(id);
}

nlohmann::json EpisodeManager::stop(const std::string& id) {
  const auto e = find(id);
  const auto handle = e->currentHandle();
  if (!handle || !isActive(e->currentStatus()))
    throw ApiError(409, "conflict", "episode '" + id + "' has ended (" + e->currentStatus() + ")");
  handle->stop();
  // A paused or still queued episode has no stepper to notice: end it here.
  const std::string status = e->currentStatus();
  if (status == "paused" || status == "queued") {
    std::lock_guard step_lock(e->step_mutex);
    const std::string now = e->currentStatus();
    if (now == "paused" || now == "queued") runStep(*e);
  }
  return get(id);
}

// A paused episode nobody stepped for the idle timeout: stopped like by a user, saying why.
void EpisodeManager::expireIdle(const std::shared_ptr<Episode>& e) {
  std::unique_lock step_lock(e->step_mutex, std::try_to_lock);
  if (!step_lock.owns_lock() || e->currentStatus() != "paused") return;  // stepped meanwhile
  {
    std::lock_guard lock(e->view_mutex);
    if (Clock::now() - e->touched < std::chrono::milliseconds(config_.manual_idle_timeout_ms))
      return;
    const int ms = config_.manual_idle_timeout_ms;
    e->stop_reason = "idle: not stepped for " +
                     (ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms");
  }
  e->handle->stop();
  runStep(*e);
}

void EpisodeManager::reaperLoop() {
  const auto idle = std::chrono::milliseconds(config_.manual_idle_timeout_ms);
  std::unique_lock lock(mutex_);
  while (!shutting_down_) {
    std::vector<std::shared_ptr<Episode>> due;
    auto wake = Clock::now() + idle;
    for (const auto& [id, e] : episodes_) {
      if (!e->manual || e->currentStatus() != "paused") continue;
      std::lock_guard view_lock(e->view_mutex);
      const auto deadline = e->touched + idle;
      if (deadline <= Clock::now())
        due.push_back(e);
      else
        wake = std::min(wake, deadline);
    }
    if (!due.empty()) {
      lock.unlock();
      for (const auto& e : due) expireIdle(e);
      lock.lock();
      continue;
    }
    reaper_cv_.wait_until(lock, wake);
  }
}

void EpisodeManager::remove(const std::string& id) {
  const auto e = findInMemory(id);
  if (!e) {
    if (config_.store && config_.store->removeEpisode(id)) return;
    throw ApiError(404, "not_found", "no episode '" + id + "'", "id");
  }
  if (isActive(e->currentStatus()))
    throw ApiError(409, "conflict", "episode '" + id + "' is " + e->currentStatus() + "; stop it first");
  {
    std::lock_guard lock(mutex_);
    episodes_.erase(id);
    std::erase(order_, id);
  }
  notify({EpisodeEvent::Kind::Removed, id, nullptr, nullptr, nullptr, 0});
}

std::size_t EpisodeManager::stopAll() {
  std::vector<std::string> active;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, e] : episodes_)
      if (isActive(e->currentStatus())) active.push_back(id);
  }
  std::size_t stopped = 0;
  for (const std::string& id : active) {
    try {
      (void)stop(id);
      ++stopped;
    } catch (const ApiError&) {
      // ended meanwhile
    }
  }
  return stopped;
}

bool EpisodeManager::usesScene(const std::string& scene_id) const {
  std::lock_guard lock(mutex_);
  return std::any_of(episodes_.begin(), episodes_.end(), [&scene_id](const auto& entry) {
    const nlohmann::json& labels = entry.second->labels;  // set before it is in the map
    return labels.is_object() && labels.value("scene_id", "") == scene_id;
  });
}

void EpisodeManager::workerLoop() {
  for (;;) {
    std::shared_ptr<Episode> e;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [this] { return shutting_down_ || !queue_.empty(); });
      if (queue_.empty()) return;  // shutting down with nothing queued
      e = queue_.front();
      queue_.pop_front();
    }
    {
      std::lock_guard lock(e->view_mutex);
      if (e->status == "queued") e->status = "running";
    }
    std::lock_guard step_lock(e->step_mutex);
    while (isActive(e->currentStatus())) runStep(*e);
  }
}

// Caller holds mutex_. Drops the oldest ended episodes past max_kept.
void EpisodeManager::forgetOldest() {
  std::size_t ended = 0;
  for (const auto& [id, e] : episodes_) ended += isActive(e->currentStatus()) ? 0 : 1;
  for (auto it = order_.begin(); ended > config_.max_kept && it != order_.end();) {
    if (isActive(episodes_.at(*it)->currentStatus())) {
      ++it;
      continue;
    }
    episodes_.erase(*it);
    it = order_.erase(it);
    --ended;
  }
}

}  // namespace apm::server
