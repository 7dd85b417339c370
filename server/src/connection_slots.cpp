#include "connection_slots.hpp"

#include <utility>

namespace apm::server {

ConnectionSlots::Slot::Slot(ConnectionSlots* owner, bool websocket, std::string origin)
    : owner_(owner), websocket_(websocket), origin_(std::move(origin)) {}

ConnectionSlots::Slot::Slot(Slot&& other) noexcept
    : owner_(std::exchange(other.owner_, nullptr)), websocket_(other.websocket_),
      origin_(std::move(other.origin_)) {}

ConnectionSlots::Slot::~Slot() {
  if (owner_) owner_->release(*this);
}

std::optional<ConnectionSlots::Slot> ConnectionSlots::http(bool past_cap) {
  std::lock_guard lock(mutex_);
  if (http_ >= caps_.http && !past_cap) return std::nullopt;
  ++http_;
  return Slot(this, false, {});
}

std::optional<ConnectionSlots::Slot> ConnectionSlots::webSocket(const std::string& origin,
                                                                std::string* why) {
  std::lock_guard lock(mutex_);
  const auto say = [why](std::string text) {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  if (websockets_ >= caps_.websockets)
    return say("the server has " + std::to_string(caps_.websockets) + " WebSockets open");
  int& mine = by_origin_[origin];
  if (mine >= caps_.websockets_per_origin) {
    if (mine == 0) by_origin_.erase(origin);
    return say("Origin '" + origin + "' has " + std::to_string(caps_.websockets_per_origin) +
               " WebSockets open");
  }
  ++mine;
  ++websockets_;
  return Slot(this, true, origin);
}

void ConnectionSlots::release(const Slot& slot) {
  std::lock_guard lock(mutex_);
  if (!slot.websocket_) {
    --http_;
    return;
  }
  --websockets_;
  const auto it = by_origin_.find(slot.origin_);
  if (it != by_origin_.end() && --it->second <= 0) by_origin_.erase(it);
}

int ConnectionSlots::httpOpen() const {
  std::lock_guard lock(mutex_);
  return http_;
}

int ConnectionSlots::webSocketsOpen() const {
  std::lock_guard lock(mutex_);
  return websockets_;
}

}  // namespace apm::server
