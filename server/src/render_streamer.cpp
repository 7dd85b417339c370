#include "apm/server/render_streamer.hpp"

#include <stdexcept>

#include "apm/server/render_topic.hpp"
#include "apm/server/ws_frame.hpp"

namespace apm::server {

RenderStreamer::RenderStreamer(std::shared_ptr<WsHub> hub, std::shared_ptr<StepRenderer> renderer)
    : hub_(std::move(hub)), renderer_(std::move(renderer)) {
  if (!hub_) throw std::invalid_argument("RenderStreamer: no hub");
  if (!renderer_) throw std::invalid_argument("RenderStreamer: no renderer");
  thread_ = std::thread([this] { loop(); });
  hook_target_->streamer = this;
  hub_->onSubscribed([target = hook_target_](const std::string& topic) {
    std::lock_guard lock(target->mutex);
    if (target->streamer) target->streamer->subscribed(topic);
  });
}

RenderStreamer::~RenderStreamer() { stop(); }

void RenderStreamer::stop() {
  {
    std::lock_guard lock(hook_target_->mutex);
    hook_target_->streamer = nullptr;
  }
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    pending_.clear();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RenderStreamer::setEpisodes(std::weak_ptr<const EpisodeManager> episodes) {
  std::lock_guard lock(mutex_);
  episodes_ = std::move(episodes);
}

void RenderStreamer::onEpisodeEvent(const EpisodeEvent& event) noexcept {
  if (event.kind != EpisodeEvent::Kind::Stepped) return;
  try {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
    }
    const auto topics = hub_->topicsStartingWith("render:" + event.id + ":");
    if (topics.empty()) return;
    {
      std::lock_guard lock(mutex_);
      for (const std::string& topic : topics) {
        const auto [it, fresh] = pending_.insert_or_assign(topic, event.step_index);
        if (!fresh) ++stats_.skipped;
      }
    }
    cv_.notify_one();
  } catch (const std::exception&) {
    // Out of memory queueing a frame: the watcher misses it, the planner goes on.
  }
}

void RenderStreamer::subscribed(const std::string& topic) {
  try {
    const auto parsed = parseRenderTopic(topic);
    if (!parsed) return;
    std::shared_ptr<const EpisodeManager> episodes;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      episodes = episodes_.lock();
    }
    if (!episodes) return;
    const std::size_t steps = episodes->get(parsed->episode_id).value("steps", std::size_t{0});
    if (steps == 0) return;  // the first step's frame comes when it is taken
    {
      std::lock_guard lock(mutex_);
      const auto [it, fresh] = pending_.insert_or_assign(topic, steps - 1);
      if (!fresh) ++stats_.skipped;
    }
    cv_.notify_one();
  } catch (const std::exception&) {
    // An unknown episode: nothing to draw; its steps never come either.
  }
}

RenderStreamerStats RenderStreamer::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RenderStreamer::loop() {
  for (;;) {
    std::string topic;
    std::size_t step = 0;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
      if (stopping_) return;
      const auto first = pending_.begin();
      topic = first->first;
      step = first->second;
      pending_.erase(first);
    }
    renderOne(topic, step);
  }
}

void RenderStreamer::renderOne(const std::string& topic, std::size_t step) {
  bool ok = false;
  try {
    const auto parsed = parseRenderTopic(topic);
    std::shared_ptr<const EpisodeManager> episodes;
    {
      std::lock_guard lock(mutex_);
      episodes = episodes_.lock();
    }
    if (parsed && episodes) {
      RenderInput input;
      input.episode_id = parsed->episode_id;
      EpisodeLog log = episodes->log(parsed->episode_id);
      episodes.reset();  // not held while drawing
      input.request = std::move(log.request);
      input.result = std::move(log.result);
      input.snapshots = std::move(log.snapshots);
      input.step = step;
      input.view = parsed->view;
      input.width_px = parsed->width_px;
      input.height_px = parsed->height_px;
      const std::vector<std::uint8_t> png = renderer_->renderPng(input);
      const nlohmann::json header{{"type", "render"}, {"episode", parsed->episode_id},
                                  {"view", parsed->view},  {"step", step},
                                  {"w", parsed->width_px}, {"h", parsed->height_px},
                                  {"mime", "image/png"}};
      hub_->publishBinary(topic, makeBinaryFrame(
                                     header, std::string_view(reinterpret_cast<const char*>(png.data()), png.size())));
      ok = true;
    }
  } catch (const std::exception&) {
    // The renderer was busy, the episode was deleted meanwhile: this frame is lost, not the next.
  }
  std::lock_guard lock(mutex_);
  ++(ok ? stats_.rendered : stats_.failed);
}

}  // namespace apm::server
