#pragma once
// Render frames for WebSocket subscribers: after each step of an episode someone watches through
// a render topic ("render:<id>:<view>[:<w>x<h>]"), that step is drawn by the StepRenderer on the
// streamer's own thread, never the planner's, and published as a binary frame (ws_frame.hpp,
// header {"type": "render", "episode", "view", "step", "w", "h", "mime": "image/png"}); a new
// subscriber first gets the episode's current step, so a page that opens mid-episode has a
// picture at once. Latest
// wins: a newer step replaces a topic's pending one, so a slow renderer skips frames (counted)
// rather than falling behind.
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "apm/server/episode_listener.hpp"
#include "apm/server/episode_manager.hpp"
#include "apm/server/step_renderer.hpp"
#include "apm/server/ws_hub.hpp"

namespace apm::server {

struct RenderStreamerStats {
  std::size_t rendered = 0;  // frames published
  std::size_t skipped = 0;   // pending steps a newer one replaced
  std::size_t failed = 0;    // renders the renderer refused or that threw (busy, episode gone)
};

class RenderStreamer final : public EpisodeListener {
 public:
  // Registers itself as the hub's subscription hook. Throws std::invalid_argument without a hub
  // or a renderer.
  RenderStreamer(std::shared_ptr<WsHub> hub, std::shared_ptr<StepRenderer> renderer);
  ~RenderStreamer() override;  // stop()
  // Drops what is pending and joins its thread; later steps are not drawn. Call it before the
  // episode manager goes away (the thread may be reading an episode's log). Idempotent.
  void stop();
  RenderStreamer(const RenderStreamer&) = delete;
  RenderStreamer& operator=(const RenderStreamer&) = delete;

  // Where the episodes' logs come from; set once the manager exists (it holds this listener, so
  // the streamer holds it weakly).
  void setEpisodes(std::weak_ptr<const EpisodeManager> episodes);

  void onEpisodeEvent(const EpisodeEvent& event) noexcept override;
  [[nodiscard]] RenderStreamerStats stats() const;

 private:
  void loop();
  void subscribed(const std::string& topic);
  void renderOne(const std::string& topic, std::size_t step);

  // What the hub's subscription hook reaches this streamer through, emptied by stop(): the hub
  // may outlive the streamer.
  struct HookTarget {
    std::mutex mutex;
    RenderStreamer* streamer = nullptr;
  };

  std::shared_ptr<WsHub> hub_;
  std::shared_ptr<StepRenderer> renderer_;
  std::shared_ptr<HookTarget> hook_target_ = std::make_shared<HookTarget>();
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::weak_ptr<const EpisodeManager> episodes_;
  std::map<std::string, std::size_t> pending_;  // topic -> newest step to draw
  RenderStreamerStats stats_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace apm::server
