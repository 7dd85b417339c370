// The target TSDF of a step, rebuilt from the episode's logged camera poses.
#include <algorithm>

#include "sim_step_renderer_views.hpp"

namespace apm::app::render {

sim::DepthRenderer& Renderers::depthFor(const EpisodeModel& episode) {
  if (!depth || !(depth_camera == episode.camera)) {
    depth = std::make_unique<sim::DepthRenderer>(episode.camera);
    depth_camera = episode.camera;
    depth_scene = 0;
  }
  if (depth_scene != episode.serial) {
    depth->setScene(episode.depth_mesh);
    depth_scene = episode.serial;
  }
  return *depth;
}

const core::TsdfVolume& TsdfRebuild::upTo(const EpisodeModel& episode,
                                          const std::vector<Eigen::Isometry3d>& poses,
                                          std::size_t step, sim::DepthRenderer& depth) {
  // The policy's grid after `step` holds the steps since the last clearing before it.
  std::size_t start = 0;
  for (const std::size_t c : episode.tsdf_cleared_after)
    if (c < step) start = std::max(start, c + 1);
  const bool same_segment = segment_start_ == start;
  const bool behind = poses_.size() <= step + 1;
  const bool same_poses =
      behind && std::equal(poses_.begin(), poses_.end(), poses.begin(),
                           [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
                             return a.matrix() == b.matrix();
                           });
  if (!volume_ || !same_segment || !behind || !same_poses || poses_.size() < start) {
    volume_.emplace(episode.tsdf, core::TsdfVolume::originForTarget(episode.rough_W.center(),
                                                                    episode.rough_W.min_m.z(),
                                                                    episode.tsdf.size_m));
    segment_start_ = start;
    poses_.assign(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(start));
  }
  for (std::size_t k = poses_.size(); k <= step; ++k) {
    volume_->integrate(depth.render(poses[k]), episode.camera.intrinsics, poses[k]);
    poses_.push_back(poses[k]);
    ++integrated_total_;
  }
  return *volume_;
}

}  // namespace apm::app::render
