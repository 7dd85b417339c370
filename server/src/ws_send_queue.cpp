#include "apm/server/ws_send_queue.hpp"

#include <algorithm>

namespace apm::server {

bool WsSendQueue::fits(const WsMessage& message) const {
  if (queue_.empty()) return true;  // a message larger than the byte cap still goes, alone
  return queue_.size() < limits_.max_messages &&
         bytes_ + message.payload->size() <= limits_.max_bytes;
}

bool WsSendQueue::dropOldest(bool droppable_only) {
  overflowed_ = true;
  const auto it = droppable_only ? std::find_if(queue_.begin(), queue_.end(),
                                                [](const WsMessage& m) { return m.droppable; })
                                 : queue_.begin();
  if (it == queue_.end()) return false;
  bytes_ -= it->payload->size();
  queue_.erase(it);
  ++dropped_total_;
  ++dropped_unreported_;
  return true;
}

bool WsSendQueue::push(WsMessage message) {
  if (!message.payload) return false;
  std::lock_guard lock(mutex_);
  while (!fits(message)) {
    if (dropOldest(true)) continue;
    if (message.droppable) {  // only kept messages wait: they matter more than this one
      overflowed_ = true;
      ++dropped_total_;
      ++dropped_unreported_;
      return false;
    }
    dropOldest(false);
  }
  bytes_ += message.payload->size();
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  queue_.push_back(std::move(message));
  const bool start_writer = !writing_;
  writing_ = true;
  return start_writer;
}

std::optional<WsMessage> WsSendQueue::pop() {
  std::lock_guard lock(mutex_);
  overflowed_ = false;
  alarmed_ = false;
  if (dropped_unreported_ > 0) {
    ++taken_;
    auto notice = std::make_shared<const std::string>(R"({"type":"dropped","count":)" +
                                                      std::to_string(dropped_unreported_) + "}");
    dropped_unreported_ = 0;
    return WsMessage{std::move(notice), false, false};
  }
  if (queue_.empty()) {
    writing_ = false;
    return std::nullopt;
  }
  WsMessage next = std::move(queue_.front());
  queue_.pop_front();
  ++taken_;
  bytes_ -= next.payload->size();
  return next;
}

std::optional<std::uint64_t> WsSendQueue::overflowAlarm() {
  std::lock_guard lock(mutex_);
  if (!overflowed_ || alarmed_) return std::nullopt;
  alarmed_ = true;
  return taken_;
}

std::uint64_t WsSendQueue::taken() const {
  std::lock_guard lock(mutex_);
  return taken_;
}

WsQueueStats WsSendQueue::stats() const {
  std::lock_guard lock(mutex_);
  return {queue_.size(), bytes_, peak_bytes_, dropped_total_};
}

}  // namespace apm::server
