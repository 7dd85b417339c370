#pragma once
// The HTTP connections still waiting for a request's headers (a new connection, or a kept-alive
// one between requests), oldest first. At the connection cap the server drops the oldest of them
// that has waited longer than a grace to make room: a slowloris client holds its slots by never
// finishing its headers, a real one sends them at once (or is idle, and reconnects). Thread-safe;
// `drop` is called outside the lock.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>

namespace apm::server {

class HeaderWatch {
 public:
  using Clock = std::chrono::steady_clock;
  using Ticket = std::uint64_t;

  // From now until end(ticket), the connection may be dropped through `drop`.
  [[nodiscard]] Ticket begin(std::function<void()> drop);
  void end(Ticket ticket);
  // Drops the oldest connection waiting longer than `grace`; false when there is none.
  bool dropOldest(Clock::duration grace);
  [[nodiscard]] std::size_t waiting() const;
  // Forgets every waiting connection (their `drop`s hold executors: cleared while the I/O context
  // they belong to still exists); a later end() of theirs does nothing.
  void clear();

 private:
  struct Entry {
    Clock::time_point since;
    std::function<void()> drop;
  };
  mutable std::mutex mutex_;
  std::map<Ticket, Entry> entries_;  // tickets grow: the first one is the oldest
  Ticket next_ = 1;
};

}  // namespace apm::server
