#pragma once
// A thread that owns state no other thread may touch and runs jobs on it one at a time, in the
// order they came. OSMesa contexts belong to the thread that made them while requests arrive on
// any I/O thread, so the simulator's renderers make their GL state on this thread, draw only here
// and destroy the state here. Callers wait for their job. At most max_pending jobs wait or run at
// once: one more is refused at once with ApiError 503 (never queued without bound), and so is
// every job still waiting when the thread is destroyed.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace apm::app {

struct GlJobThreadConfig {
  std::size_t max_pending = 8;  // jobs queued or running, at least 1; one more -> 503
  // Words of the 503 messages: "<name> busy: <n> <jobs> under way; try again" and
  // "the <name> is shutting down".
  std::string name = "worker";
  std::string jobs = "jobs";
};

struct GlJobThreadStats {
  std::size_t pending = 0;   // queued + running
  std::size_t finished = 0;  // jobs that ran (returned or threw)
  std::size_t refused = 0;   // refused with 503 (queue full or shutting down)
  std::thread::id thread;    // the one thread jobs run on
};

class GlJobThread {
 public:
  // Starts the thread and runs `make_state` on it first; what it throws is rethrown here once the
  // thread has ended. `destroy_state` runs on the thread last. std::invalid_argument for
  // max_pending 0 or a missing function.
  GlJobThread(GlJobThreadConfig config, std::function<void()> make_state, std::function<void()> destroy_state);
  ~GlJobThread();  // refuses what still waits (503), lets the running job end, joins
  GlJobThread(const GlJobThread&) = delete;
  GlJobThread& operator=(const GlJobThread&) = delete;

  // Runs `job` on the thread and waits for it; rethrows what it throws. ApiError 503 when
  // max_pending jobs are under way or the thread is shutting down.
  void run(std::function<void()> job);

  [[nodiscard]] std::size_t pending() const;
  [[nodiscard]] GlJobThreadStats stats() const;

 private:
  struct Job;
  void loop();

  GlJobThreadConfig config_;
  std::function<void()> destroy_state_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Job>> queue_;
  bool stopping_ = false;
  GlJobThreadStats stats_;
  std::thread thread_;
};

}  // namespace apm::app
