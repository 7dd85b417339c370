#include "gl_job_thread.hpp"

#include <future>
#include <stdexcept>
#include <utility>

#include "apm/server/api_error.hpp"

namespace apm::app {

// The caller waits for `done`, so what `work` refers to outlives the job.
struct GlJobThread::Job {
  std::function<void()> work;
  std::promise<void> done;
};

GlJobThread::GlJobThread(GlJobThreadConfig config, std::function<void()> make_state,
                         std::function<void()> destroy_state)
    : config_(std::move(config)), destroy_state_(std::move(destroy_state)) {
  if (config_.max_pending < 1) throw std::invalid_argument("GlJobThreadConfig: max_pending must be at least 1");
  if (!make_state || !destroy_state_) throw std::invalid_argument("GlJobThread: make_state and destroy_state are required");
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  thread_ = std::thread([this, &started, &make_state] {
    try {
      make_state();
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    {
      std::lock_guard lock(mutex_);
      stats_.thread = std::this_thread::get_id();
    }
    started.set_value();
    loop();
  });
  try {
    ready.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

GlJobThread::~GlJobThread() {
  std::deque<std::shared_ptr<Job>> refused;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    refused.swap(queue_);
    stats_.refused += refused.size();
    stats_.pending -= refused.size();
  }
  const std::string why = std::string("the ").append(config_.name).append(" is shutting down");
  for (const auto& job : refused)
    job->done.set_exception(std::make_exception_ptr(server::ApiError(503, "unavailable", why)));
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void GlJobThread::run(std::function<void()> job) {
  auto queued = std::make_shared<Job>();
  queued->work = std::move(job);
  std::future<void> finished = queued->done.get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || stats_.pending >= config_.max_pending) {
      ++stats_.refused;
      throw server::ApiError(503, "unavailable",
                             std::string(config_.name)
                                 .append(" busy: ")
                                 .append(std::to_string(stats_.pending))
                                 .append(" ")
                                 .append(config_.jobs)
                                 .append(" under way; try again"));
    }
    queue_.push_back(queued);
    ++stats_.pending;
  }
  cv_.notify_one();
  finished.get();  // rethrows the job's error (ApiError passes through)
}

void GlJobThread::loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) break;  // stopping, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    std::exception_ptr error;
    try {
      job->work();
    } catch (...) {
      error = std::current_exception();
    }
    {
      // Counted before the caller wakes, so its stats() sees this job ended.
      std::lock_guard lock(mutex_);
      --stats_.pending;
      ++stats_.finished;
    }
    if (error)
      job->done.set_exception(error);
    else
      job->done.set_value();
  }
  destroy_state_();  // GL contexts are destroyed on the thread that made them
}

std::size_t GlJobThread::pending() const {
  std::lock_guard lock(mutex_);
  return stats_.pending;
}

GlJobThreadStats GlJobThread::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace apm::app
