#include "apm/app/sim_step_renderer.hpp"

#include <algorithm>
#include <functional>
#include <future>
#include <list>
#include <stdexcept>
#include <string>

#include "apm/io/png.hpp"
#include "apm/server/api_error.hpp"
#include "sim_step_renderer_views.hpp"

namespace apm::app {

std::string SimStepRendererConfig::validate() const {
  std::string err;
  if (max_pending < 1 || max_pending > 1024) err += "max_pending must be in [1, 1024]; ";
  if (cached_episodes < 1 || cached_episodes > 64) err += "cached_episodes must be in [1, 64]; ";
  return err;
}

// The caller waits for `done`, so what `work` refers to outlives the job.
struct SimStepRenderer::Job {
  std::function<void(Worker&)> work;  // leaves its answer where the caller reads it
  bool surface = false;               // counted as a surface, not a render
  std::promise<void> done;
};

// Everything that lives on the render thread: the renderers (GL) and the episodes drawn lately.
struct SimStepRenderer::Worker {
  struct Episode {
    std::string id;
    render::EpisodeModel model;
    std::vector<std::shared_ptr<const std::string>> texts;  // the snapshots parsed below
    std::vector<render::Step> steps;
    render::TsdfRebuild tsdf;
    // The surface of the volume as it was at tsdf generation `surface_generation` (0: none).
    std::uint64_t surface_generation = 0;
    server::StepSurface surface;
  };

  explicit Worker(std::size_t cache_size) : cache_size_(cache_size) {}

  std::vector<std::uint8_t> render(const server::RenderInput& in) {
    Episode& e = episode(in);
    e.model.tsdf_cleared_after = render::tsdfClearedAfter(in);
    parseSteps(e, in);
    const render::Step& step = e.steps[in.step];
    const int w = in.width_px;
    const int h = in.height_px;
    sim::RgbImage img;
    if (in.view == "overview") {
      img = render::drawOverview(r_, e.model, e.steps, in.step, w, h);
    } else if (in.view == "tsdf") {
      img = render::drawTsdf(r_, e.model, tsdfAfter(e, in.step), step, w, h);
    } else if (in.view == "ig") {
      img = render::drawIg(r_, e.model, step, w, h);
    } else if (in.view == "paths") {
      img = render::drawPaths(r_, e.model, step, w, h);
    } else {
      img = render::drawDepth(r_, e.model, step, w, h);
    }
    return io::encodePng(img.width_px, img.height_px, io::PngColor::Rgb8, img.rgb);
  }

  // The surface after in.step, extracted again only when the volume changed since the last one.
  server::StepSurface surface(const server::StepInput& in) {
    Episode& e = episode(in);
    e.model.tsdf_cleared_after = render::tsdfClearedAfter(in);
    parseSteps(e, in);
    const core::TsdfVolume& volume = tsdfAfter(e, in.step);
    if (e.surface_generation != e.tsdf.generation()) {
      e.surface = render::surfaceOf(volume);
      e.surface_generation = e.tsdf.generation();
      ++surfaces_extracted;
    }
    return e.surface;
  }

  std::size_t integrated_views = 0;    // depth images integrated into rebuilt TSDFs
  std::size_t surfaces_extracted = 0;  // surfaces extracted (not answered from the cache)

 private:
  const core::TsdfVolume& tsdfAfter(Episode& e, std::size_t step) {
    std::vector<Eigen::Isometry3d> poses;
    poses.reserve(step + 1);
    for (std::size_t k = 0; k <= step; ++k) poses.push_back(e.steps[k].T_W_C);
    const std::size_t before = e.tsdf.integratedViews();
    const core::TsdfVolume& volume = e.tsdf.upTo(e.model, poses, step, r_.depthFor(e.model));
    integrated_views += e.tsdf.integratedViews() - before;
    return volume;
  }

  // The cached episode for this input (most recent first), parsed again when its request or
  // config changed.
  Episode& episode(const server::StepInput& in) {
    auto it = std::find_if(cache_.begin(), cache_.end(), [&](const Episode& e) { return e.id == in.episode_id; });
    if (it != cache_.end() && it->model.key != render::episodeKey(in)) {
      cache_.erase(it);
      it = cache_.end();
    }
    if (it == cache_.end()) {
      Episode fresh;
      fresh.id = in.episode_id;
      fresh.model = render::parseEpisode(in);
      cache_.push_front(std::move(fresh));
      while (cache_.size() > cache_size_) cache_.pop_back();
      return cache_.front();
    }
    cache_.splice(cache_.begin(), cache_, it);
    return cache_.front();
  }

  // Parses the snapshots up to in.step that are not parsed yet (the same text object is the same
  // step; a different one is parsed again).
  static void parseSteps(Episode& e, const server::StepInput& in) {
    const std::size_t n = in.step + 1;
    std::size_t same = 0;
    while (same < std::min(n, e.texts.size()) && e.texts[same] == in.snapshots[same]) ++same;
    e.texts.resize(same);
    e.steps.resize(same);
    for (std::size_t k = same; k < n; ++k) {
      if (!in.snapshots[k]) throw server::ApiError(422, "out_of_range", "cannot draw: step: no snapshot", "step");
      e.steps.push_back(render::parseStep(*in.snapshots[k]));
      e.texts.push_back(in.snapshots[k]);
    }
  }

  std::size_t cache_size_;
  render::Renderers r_;
  std::list<Episode> cache_;
};

SimStepRenderer::SimStepRenderer(SimStepRendererConfig config) : config_(config) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument(std::string("SimStepRendererConfig: ").append(err));
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  thread_ = std::thread([this, &started] {
    try {
      worker_ = std::make_unique<Worker>(config_.cached_episodes);
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    {
      std::lock_guard lock(mutex_);
      stats_.render_thread = std::this_thread::get_id();
    }
    started.set_value();
    loop();
  });
  try {
    ready.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

SimStepRenderer::~SimStepRenderer() {
  std::deque<std::shared_ptr<Job>> refused;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    refused.swap(queue_);
  }
  for (const auto& job : refused)
    job->done.set_exception(std::make_exception_ptr(
        server::ApiError(503, "unavailable", "the renderer is shutting down")));
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::vector<std::uint8_t> SimStepRenderer::renderPng(const server::RenderInput& input) {
  server::checkRenderInput(input);
  std::vector<std::uint8_t> png;
  run([&](Worker& w) { png = w.render(input); }, false);
  return png;
}

server::StepSurface SimStepRenderer::surface(const server::StepInput& input) {
  server::checkStepInput(input);
  server::StepSurface out;
  run([&](Worker& w) { out = w.surface(input); }, true);
  return out;
}

void SimStepRenderer::run(std::function<void(Worker&)> work, bool surface) {
  auto job = std::make_shared<Job>();
  job->work = std::move(work);
  job->surface = surface;
  std::future<void> finished = job->done.get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || pending_ >= config_.max_pending) {
      ++stats_.refused;
      throw server::ApiError(503, "unavailable",
                             std::string("renderer busy: ").append(std::to_string(pending_)).append(
                                 " renders under way; try again"));
    }
    queue_.push_back(job);
    ++pending_;
  }
  cv_.notify_one();
  finished.get();  // rethrows the job's error (ApiError passes through)
}

void SimStepRenderer::loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) break;  // stopping, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    std::exception_ptr error;
    try {
      job->work(*worker_);
    } catch (...) {
      error = std::current_exception();
    }
    {
      // Counted before the caller wakes, so its stats() sees this job.
      std::lock_guard lock(mutex_);
      --pending_;
      if (!error) ++(job->surface ? stats_.surfaces : stats_.rendered);
      stats_.tsdf_views_integrated = worker_->integrated_views;
      stats_.surfaces_extracted = worker_->surfaces_extracted;
      stats_.ran_on.insert(std::this_thread::get_id());
    }
    if (error)
      job->done.set_exception(error);
    else
      job->done.set_value();
  }
  worker_.reset();  // GL contexts are destroyed on the thread that made them
}

std::size_t SimStepRenderer::pending() const {
  std::lock_guard lock(mutex_);
  return pending_;
}

SimStepRendererStats SimStepRenderer::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace apm::app
