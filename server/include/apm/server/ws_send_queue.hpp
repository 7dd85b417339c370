#pragma once
// One WebSocket session's bounded send queue (flow control after foxglove's server): messages
// wait here while the one write in flight goes out. When a message does not fit, the oldest
// droppable ones (steps, frames: a newer one supersedes them) go first, latest wins; only if
// none is left does the new message itself go (when droppable) or the oldest kept one. Every
// loss is counted, and the client is told how many before its next message. Thread-safe: the
// hub pushes from episode workers, the session's writer pops on its strand.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace apm::server {

struct WsMessage {
  std::shared_ptr<const std::string> payload;  // shared by every subscriber, never copied
  bool binary = false;
  bool droppable = false;  // a step or a frame; status messages and replies are kept
};

struct WsQueueLimits {
  std::size_t max_messages = 256;    // waiting to be written (the one in flight excluded)
  std::size_t max_bytes = 8u << 20;  // their payload bytes; one larger message still goes alone
};

struct WsQueueStats {
  std::size_t queued_messages = 0;
  std::size_t queued_bytes = 0;
  std::size_t peak_queued_bytes = 0;  // the most ever waiting at once
  std::uint64_t dropped = 0;          // messages lost since the start
};

class WsSendQueue {
 public:
  explicit WsSendQueue(WsQueueLimits limits) : limits_(limits) {}

  // Queues the message, dropping what it must. Returns true when no write was in flight: the
  // caller must start the writer, which then pops until the queue is empty.
  bool push(WsMessage message);
  // The next message to write: {"type":"dropped","count":n} first when messages were lost
  // since the last notice. Empty when nothing waits; the writer is then idle and the next
  // push returns true again.
  std::optional<WsMessage> pop();
  [[nodiscard]] WsQueueStats stats() const;

  // Once per overflow (a push had to drop) until the next pop: how many messages had been taken
  // then, so the caller can tell later whether the client has taken any since. Empty otherwise.
  [[nodiscard]] std::optional<std::uint64_t> overflowAlarm();
  // Messages popped so far (what the writer has taken for the client).
  [[nodiscard]] std::uint64_t taken() const;

 private:
  bool fits(const WsMessage& message) const;
  bool dropOldest(bool droppable_only);

  WsQueueLimits limits_;
  mutable std::mutex mutex_;
  std::deque<WsMessage> queue_;
  std::size_t bytes_ = 0;
  std::size_t peak_bytes_ = 0;
  std::uint64_t dropped_total_ = 0;
  std::uint64_t dropped_unreported_ = 0;
  std::uint64_t taken_ = 0;
  bool overflowed_ = false;  // since the last pop
  bool alarmed_ = false;     // overflowAlarm() said so since the last pop
  bool writing_ = false;
};

}  // namespace apm::server
