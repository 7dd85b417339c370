#include "apm/server/ws_hub.hpp"

#include "apm/server/render_topic.hpp"
#include "apm/server/utf8.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace apm::server {
namespace {

constexpr std::size_t kMaxIdChars = 128;

bool isIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.';
}

const char* eventName(EpisodeEvent::Kind kind) {
  switch (kind) {
    case EpisodeEvent::Kind::Created:
      return "created";
    case EpisodeEvent::Kind::Stepped:
      return "stepped";
    case EpisodeEvent::Kind::Ended:
      return "ended";
    case EpisodeEvent::Kind::Removed:
      return "removed";
  }
  return "unknown";
}

// The server's wall clock in ms since the epoch, to the microsecond: a browser subtracts it from
// its own clock to measure how long a step took to reach the screen.
double unixMilliseconds() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count()) / 1000.0;
}

// Concatenated, not parsed and dumped again: the snapshot is already JSON text.
std::shared_ptr<const std::string> stepMessage(const EpisodeEvent& event) {
  const std::string id = dumpJson(event.id);
  const std::string index = std::to_string(event.step_index);
  const std::string sent = nlohmann::json(unixMilliseconds()).dump();
  std::string text;
  text.reserve(96 + id.size() + event.snapshot->size());
  text.append(R"({"type":"step","episode":)").append(id);
  text.append(R"(,"index":)").append(index);
  text.append(R"(,"sent_unix_ms":)").append(sent);
  text.append(R"(,"snapshot":)").append(*event.snapshot).append("}");
  return std::make_shared<const std::string>(std::move(text));
}

std::shared_ptr<const std::string> statusMessage(const EpisodeEvent& event) {
  const nlohmann::json message{{"type", "episode"},
                               {"event", eventName(event.kind)},
                               {"episode", event.id},
                               {"view", event.view}};
  return std::make_shared<const std::string>(dumpJson(message));
}

}  // namespace

std::string WsHubConfig::validate() const {
  std::string err;
  if (queue.max_messages < 1 || queue.max_messages > 1'000'000)
    err += "queue.max_messages must be in [1, 1000000]; ";
  if (queue.max_bytes < 1024 || queue.max_bytes > (std::size_t{1} << 32))
    err += "queue.max_bytes must be in [1024, 2^32]; ";
  if (max_subscriptions < 1 || max_subscriptions > 10'000)
    err += "max_subscriptions must be in [1, 10000]; ";
  if (max_incoming_message_bytes < 256 || max_incoming_message_bytes > (std::size_t{1} << 24))
    err += "max_incoming_message_bytes must be in [256, 2^24]; ";
  if (close_grace_ms < 0 || close_grace_ms > 60'000)
    err += "close_grace_ms must be in [0, 60000]; ";
  if (stall_timeout_ms < 50 || stall_timeout_ms > 3'600'000)
    err += "stall_timeout_ms must be in [50, 3600000]; ";
  return err;
}

WsHub::WsHub(WsHubConfig config) : config_(config) {
  if (const auto err = config_.validate(); !err.empty())
    throw std::invalid_argument("websocket hub config: " + err);
}

std::string WsHub::topicError(const std::string& topic) {
  if (topic == "episodes") return {};
  if (topic.rfind("render:", 0) == 0) {
    std::string why;
    return parseRenderTopic(topic, &why) ? std::string() : why;
  }
  for (const std::string prefix : {"episode:", "sweep:"}) {
    if (topic.rfind(prefix, 0) != 0) continue;
    const std::string id = topic.substr(prefix.size());
    if (id.empty() || id.size() > kMaxIdChars || !std::all_of(id.begin(), id.end(), isIdChar))
      return "the id in '" + echoText(topic) + "' must be 1 to 128 letters, digits, '-', '_' or '.'";
    return {};
  }
  return "unknown topic '" + echoText(topic, kMaxIdChars) +
         "' (expected 'episodes', 'episode:<id>', 'sweep:<id>' or 'render:<id>:<view>')";
}

std::size_t WsHub::fanOut(const std::string& topic_a, const std::string& topic_b,
                          const WsMessage& message) {
  std::lock_guard lock(mutex_);
  std::vector<WsSubscriber*> targets;
  for (const std::string* topic : {&topic_a, &topic_b}) {
    if (topic->empty()) continue;
    const auto it = topics_.find(*topic);
    if (it != topics_.end()) targets.insert(targets.end(), it->second.begin(), it->second.end());
  }
  std::sort(targets.begin(), targets.end());  // one delivery per subscriber of both topics
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  // Under the lock: a subscriber that detached is never delivered to afterwards.
  for (WsSubscriber* s : targets) s->deliver(message);
  return targets.size();
}

void WsHub::onEpisodeEvent(const EpisodeEvent& event) noexcept {
  try {
    const bool step = event.kind == EpisodeEvent::Kind::Stepped;
    if (step && !event.snapshot) return;
    WsMessage message{step ? stepMessage(event) : statusMessage(event), false, step};
    fanOut("episode:" + event.id, "episodes", message);
  } catch (const std::exception&) {
    // Out of memory building the message: the clients miss it, the planner goes on.
  }
}

std::size_t WsHub::publish(const std::string& topic, std::shared_ptr<const std::string> text,
                           bool droppable) {
  if (!text) return 0;
  return fanOut(topic, {}, WsMessage{std::move(text), false, droppable});
}

std::size_t WsHub::publishBinary(const std::string& topic,
                                 std::shared_ptr<const std::string> frame) {
  if (!frame) return 0;
  return fanOut(topic, {}, WsMessage{std::move(frame), true, true});
}

void WsHub::attach(WsSubscriber& subscriber) {
  std::lock_guard lock(mutex_);
  subscribers_[&subscriber];
}

WsHub::SubscribeResult WsHub::subscribe(WsSubscriber& subscriber, const std::string& topic) {
  if (!topicError(topic).empty()) return SubscribeResult::BadTopic;
  {
    std::lock_guard lock(mutex_);
    auto& mine = subscribers_[&subscriber];
    if (!mine.count(topic) && mine.size() >= config_.max_subscriptions)
      return SubscribeResult::TooMany;
    mine.insert(topic);
    topics_[topic].insert(&subscriber);
  }
  if (on_subscribed_) on_subscribed_(topic);
  return SubscribeResult::Ok;
}

void WsHub::onSubscribed(std::function<void(const std::string& topic)> hook) {
  on_subscribed_ = std::move(hook);
}

bool WsHub::unsubscribe(WsSubscriber& subscriber, const std::string& topic) {
  std::lock_guard lock(mutex_);
  const auto s = subscribers_.find(&subscriber);
  if (s == subscribers_.end() || !s->second.erase(topic)) return false;
  const auto t = topics_.find(topic);
  t->second.erase(&subscriber);
  if (t->second.empty()) topics_.erase(t);
  return true;
}

void WsHub::detach(WsSubscriber& subscriber) {
  std::lock_guard lock(mutex_);
  const auto s = subscribers_.find(&subscriber);
  if (s == subscribers_.end()) return;
  for (const std::string& topic : s->second) {
    const auto t = topics_.find(topic);
    t->second.erase(&subscriber);
    if (t->second.empty()) topics_.erase(t);
  }
  subscribers_.erase(s);
}

std::vector<std::string> WsHub::topicsStartingWith(const std::string& prefix) const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (auto it = topics_.lower_bound(prefix); it != topics_.end() && it->first.rfind(prefix, 0) == 0; ++it)
    out.push_back(it->first);
  return out;
}

WsHubStats WsHub::stats() const {
  std::lock_guard lock(mutex_);
  WsHubStats out;
  out.sessions = subscribers_.size();
  for (const auto& [subscriber, topics] : subscribers_) {
    out.subscriptions += topics.size();
    const WsQueueStats q = subscriber->queueStats();
    out.queued_bytes += q.queued_bytes;
    out.peak_queued_bytes = std::max(out.peak_queued_bytes, q.peak_queued_bytes);
    out.dropped += q.dropped;
  }
  out.stalled_closed = stalled_closed_.load();
  return out;
}

}  // namespace apm::server
