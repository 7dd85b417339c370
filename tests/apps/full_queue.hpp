#pragma once
// For the renderers' bounded queues (max_pending 1): is a second call refused with 503 while a
// slow one holds the only slot?
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>

#include "apm/server/api_error.hpp"

namespace apm::app::test {

// Starts `slow(attempt)` on a thread, waits until `pending()` counts it (or it ended) and calls
// `second`. The slow call may end before the second comes, so it tries up to `attempts` times.
// Returns the message of the first 503, empty if there was none.
inline std::string refusalWhileBusy(const std::function<std::size_t()>& pending,
                                    const std::function<void(int attempt)>& slow,
                                    const std::function<void()>& second, int attempts = 5) {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    std::atomic<bool> done{false};
    std::thread holder([&] {
      slow(attempt);
      done = true;
    });
    while (pending() == 0 && !done) std::this_thread::yield();
    std::string refusal;
    try {
      second();
    } catch (const server::ApiError& e) {
      if (e.status() == 503) refusal = e.what();
    }
    holder.join();
    if (!refusal.empty()) return refusal;
  }
  return {};
}

}  // namespace apm::app::test
