#include "header_watch.hpp"

#include <utility>

namespace apm::server {

HeaderWatch::Ticket HeaderWatch::begin(std::function<void()> drop) {
  std::lock_guard lock(mutex_);
  const Ticket t = next_++;
  entries_.emplace(t, Entry{Clock::now(), std::move(drop)});
  return t;
}

void HeaderWatch::end(Ticket ticket) {
  std::lock_guard lock(mutex_);
  entries_.erase(ticket);
}

bool HeaderWatch::dropOldest(Clock::duration grace) {
  std::function<void()> drop;
  {
    std::lock_guard lock(mutex_);
    if (entries_.empty() || Clock::now() - entries_.begin()->second.since < grace) return false;
    drop = std::move(entries_.begin()->second.drop);
    entries_.erase(entries_.begin());
  }
  if (drop) drop();
  return true;
}

void HeaderWatch::clear() {
  std::map<Ticket, Entry> entries;
  {
    std::lock_guard lock(mutex_);
    entries.swap(entries_);
  }
}  // the drops are destroyed here, outside the lock

std::size_t HeaderWatch::waiting() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace apm::server
