#pragma once
// The server's step renders in the internal simulator (server::StepRenderer over OSMesa).
// OSMesa contexts belong to a thread and requests arrive on any I/O thread, so every render runs
// on one render thread that owns all GL state; callers wait for their job. At most max_pending
// renders wait or run at once; one more is refused with ApiError 503 "renderer busy" at once
// (never queued without bound). Surfaces run on the same thread and count against the same
// limit. Per episode the thread keeps the parsed scene, the TSDF rebuilt so far and the last
// surface extracted from it (the last few episodes), so stepping through an episode's tsdf view
// or surface integrates one depth image per step, and asking again for the same surface
// extracts nothing.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "apm/server/step_renderer.hpp"

namespace apm::app {

class GlJobThread;

struct SimStepRendererConfig {
  std::size_t max_pending = 8;      // renders queued or running; one more -> 503
  std::size_t cached_episodes = 4;  // episodes whose scene and rebuilt TSDF are kept (LRU)
  [[nodiscard]] std::string validate() const;
};

struct SimStepRendererStats {
  std::size_t rendered = 0;      // renders that returned a picture
  std::size_t surfaces = 0;      // surface requests answered
  std::size_t surfaces_extracted = 0;     // of those, the ones not answered from the cache
  std::size_t refused = 0;       // refused with 503 (renders and surfaces)
  std::size_t tsdf_views_integrated = 0;  // depth images integrated into rebuilt TSDFs
  std::thread::id render_thread;          // the one thread that touches GL
  std::set<std::thread::id> ran_on;       // every thread a render ran on (just render_thread)
};

class SimStepRenderer final : public server::StepRenderer {
 public:
  // Starts the render thread (its GL contexts are made there). Throws std::invalid_argument
  // for a bad config, std::runtime_error if OSMesa cannot make a context.
  explicit SimStepRenderer(SimStepRendererConfig config = {});
  ~SimStepRenderer() override;  // refuses what still waits (503) and joins the thread
  SimStepRenderer(const SimStepRenderer&) = delete;
  SimStepRenderer& operator=(const SimStepRenderer&) = delete;

  // Blocks until the picture is drawn. ApiError 422 (view, w, h, step, or an episode it cannot
  // read), 503 when max_pending renders are under way.
  [[nodiscard]] std::vector<std::uint8_t> renderPng(const server::RenderInput& input) override;
  // Blocks until the surface is extracted. ApiError 422 (step, or an episode it cannot read),
  // 503 when max_pending renders are under way.
  [[nodiscard]] server::StepSurface surface(const server::StepInput& input) override;

  [[nodiscard]] std::size_t pending() const;
  [[nodiscard]] SimStepRendererStats stats() const;

 private:
  struct Worker;
  // Runs `work` on the render thread and waits for it (503 when the queue is full).
  void run(const std::function<void(Worker&)>& work, bool surface);
  // Counts a job that ended (on the render thread, before its caller wakes).
  void count(bool surface, bool ok);

  SimStepRendererConfig config_;
  mutable std::mutex stats_mutex_;
  SimStepRendererStats stats_;      // all but refused and render_thread, which thread_ keeps
  std::unique_ptr<Worker> worker_;  // made, used and destroyed on the render thread only
  std::unique_ptr<GlJobThread> thread_;
};

}  // namespace apm::app
