#include "apm/app/sim_step_renderer.hpp"

#include <algorithm>
#include <functional>
#include <list>
#include <stdexcept>
#include <string>

#include "apm/io/png.hpp"
#include "apm/server/api_error.hpp"
#include "gl_job_thread.hpp"
#include "sim_step_renderer_views.hpp"

namespace apm::app {

std::string SimStepRendererConfig::validate() const {
  std::string err;
  if (max_pending < 1 || max_pending > 1024) err += "max_pending must be in [1, 1024]; ";
  if (cached_episodes < 1 || cached_episodes > 64) err += "cached_episodes must be in [1, 64]; ";
  return err;
}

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
  thread_ = std::make_unique<GlJobThread>(
      GlJobThreadConfig{config_.max_pending, "renderer", "renders"},
      [this] { worker_ = std::make_unique<Worker>(config_.cached_episodes); }, [this] { worker_.reset(); });
}

// The thread goes first: it refuses what waits and destroys the worker on the render thread.
SimStepRenderer::~SimStepRenderer() { thread_.reset(); }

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

void SimStepRenderer::run(const std::function<void(Worker&)>& work, bool surface) {
  thread_->run([&] {
    try {
      work(*worker_);
    } catch (...) {
      count(surface, false);
      throw;
    }
    count(surface, true);
  });
}

void SimStepRenderer::count(bool surface, bool ok) {
  std::lock_guard lock(stats_mutex_);
  if (ok) ++(surface ? stats_.surfaces : stats_.rendered);
  stats_.tsdf_views_integrated = worker_->integrated_views;
  stats_.surfaces_extracted = worker_->surfaces_extracted;
  stats_.ran_on.insert(std::this_thread::get_id());
}

std::size_t SimStepRenderer::pending() const { return thread_->pending(); }

SimStepRendererStats SimStepRenderer::stats() const {
  const GlJobThreadStats t = thread_->stats();
  std::lock_guard lock(stats_mutex_);
  SimStepRendererStats out = stats_;
  out.refused = t.refused;
  out.render_thread = t.thread;
  return out;
}

}  // namespace apm::app
