#pragma once
// The WebSocket fan-out: which session listens to which topic, and the messages every change
// becomes. Topics: "episode:<id>" (one episode's steps and status), "episodes" (every
// episode's), "sweep:<id>" (what the sweep manager publishes). A message is built once per
// event and its text shared by every subscriber; delivering it only queues it on each
// subscriber's bounded send queue and wakes its writer, so an episode worker never waits for a
// client (O(subscribers), no I/O).
//
// Server -> client messages (text, JSON):
//   {"type":"step","episode":id,"index":k,"sent_unix_ms":t,"snapshot":<the step's snapshot>}
//       droppable; t: the server's wall clock when the message was built (ms since the epoch,
//       fractional), so a client can measure how long the step took to reach it
//   {"type":"sweep","view":<the sweep's view>}  on "sweep:<id>", after every change
//   {"type":"episode","event":"created"|"ended"|"removed","episode":id,"view":<view|null>}
//   {"type":"subscribed"|"unsubscribed","topic":t}, {"type":"pong"}
//   {"type":"error","message":m,"field"?:f}     a bad client message; the session goes on
//   {"type":"dropped","count":n}                n messages were lost before the next one
//   binary frames: see ws_frame.hpp
// Client -> server: {"op":"subscribe"|"unsubscribe","topic":t}, {"op":"ping"}.
// Render frames: topic "render:<id>:<view>[:<w>x<h>]" (render_topic.hpp), filled by a
// RenderStreamer with one binary frame per step.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "apm/server/episode_listener.hpp"
#include "apm/server/ws_send_queue.hpp"

namespace apm::server {

struct WsHubConfig {
  WsQueueLimits queue;                                 // per session: see WsQueueLimits' defaults
  std::size_t max_subscriptions = 64;                  // per session; more is an error message
  std::size_t max_incoming_message_bytes = 16 * 1024;  // a larger client message closes (1009)
  int close_grace_ms = 1000;  // HttpServer::stop() waits this long for close handshakes
  // A session whose queue overflows and whose client then takes nothing for this long is
  // disconnected (a client that stopped reading).
  int stall_timeout_ms = 10'000;
  // Empty when usable; otherwise what is wrong, naming the field.
  [[nodiscard]] std::string validate() const;
};

// What the hub delivers to: a WebSocket session (or a test's stand-in).
class WsSubscriber {
 public:
  virtual ~WsSubscriber() = default;
  // Called with the hub's lock held, from any thread: must only queue and wake its writer.
  virtual void deliver(const WsMessage& message) noexcept = 0;
  [[nodiscard]] virtual WsQueueStats queueStats() const = 0;
};

struct WsHubStats {
  std::size_t sessions = 0;           // attached subscribers
  std::size_t subscriptions = 0;      // (subscriber, topic) pairs
  std::size_t queued_bytes = 0;       // waiting in every send queue
  std::size_t peak_queued_bytes = 0;  // the most one queue ever held
  std::uint64_t dropped = 0;          // messages lost, summed over attached subscribers
  std::uint64_t stalled_closed = 0;   // sessions disconnected for not reading, since the start
};

class WsHub final : public EpisodeListener {
 public:
  enum class SubscribeResult { Ok, BadTopic, TooMany };

  // Throws std::invalid_argument for an invalid config.
  explicit WsHub(WsHubConfig config = {});

  void onEpisodeEvent(const EpisodeEvent& event) noexcept override;
  // Sends `text` (a JSON object with a "type", sent as is) to the topic's subscribers; a
  // droppable one may be superseded by later ones on a slow client (progress), a kept one is
  // not (a sweep's end). Returns how many subscribers it was queued for.
  std::size_t publish(const std::string& topic, std::shared_ptr<const std::string> text,
                      bool droppable = true);
  // The same with a binary message (makeBinaryFrame), always droppable.
  std::size_t publishBinary(const std::string& topic, std::shared_ptr<const std::string> frame);

  // The sessions' side. A subscriber is attached from its first subscription (or attach())
  // until detach(), which it must call before it is destroyed.
  void attach(WsSubscriber& subscriber);
  SubscribeResult subscribe(WsSubscriber& subscriber, const std::string& topic);
  bool unsubscribe(WsSubscriber& subscriber, const std::string& topic);  // false: was not
  void detach(WsSubscriber& subscriber);

  // Called after each successful subscription, on the subscriber's thread, outside the hub's
  // lock (the render streamer draws the current step for a new render subscriber). Set it
  // before the server starts.
  void onSubscribed(std::function<void(const std::string& topic)> hook);

  // The topics someone listens to that start with `prefix` ("render:episode-3:").
  [[nodiscard]] std::vector<std::string> topicsStartingWith(const std::string& prefix) const;

  [[nodiscard]] const WsHubConfig& config() const { return config_; }
  [[nodiscard]] WsHubStats stats() const;
  // A session disconnected its client for not reading (for stats()).
  void countStalledClose() { ++stalled_closed_; }

  // Empty when `topic` is one of the forms above; otherwise why not.
  [[nodiscard]] static std::string topicError(const std::string& topic);

 private:
  std::size_t fanOut(const std::string& topic_a, const std::string& topic_b,
                     const WsMessage& message);

  WsHubConfig config_;
  std::function<void(const std::string&)> on_subscribed_;
  mutable std::mutex mutex_;
  std::map<std::string, std::set<WsSubscriber*>> topics_;
  std::map<WsSubscriber*, std::set<std::string>> subscribers_;
  std::atomic<std::uint64_t> stalled_closed_{0};
};

}  // namespace apm::server
