// The target TSDF of a step, rebuilt from the episode's logged camera poses, and its surface.
#include <algorithm>

#include "apm/core/surface_extraction.hpp"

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
    ++generation_;
  }
  for (std::size_t k = poses_.size(); k <= step; ++k) {
    volume_->integrate(depth.render(poses[k]), episode.camera.intrinsics, poses[k]);
    poses_.push_back(poses[k]);
    ++integrated_total_;
    ++generation_;
  }
  return *volume_;
}

namespace {

// Central differences of the interpolated TSDF at p_W, half a voxel either side.
Eigen::Vector3d tsdfGradient(const core::TsdfVolume& volume, const Eigen::Vector3d& p_W) {
  const double h = 0.5 * volume.voxelSize_m();
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
    g[a] = volume.sampleTsdf(p_W + d) - volume.sampleTsdf(p_W - d);
  }
  return g;
}

}  // namespace

server::StepSurface surfaceOf(const core::TsdfVolume& volume) {
  const core::TriangleMesh mesh = core::extractSurfaceMesh(volume);
  std::vector<Eigen::Vector3d> normal_sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[std::size_t(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[std::size_t(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[std::size_t(t[2])].cast<double>();
    const Eigen::Vector3d twice_area_normal = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normal_sum[std::size_t(t[k])] += twice_area_normal;
  }
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) used[std::size_t(t[k])] = true;
  server::StepSurface out;
  out.voxel_size_m = volume.voxelSize_m();
  std::vector<std::uint32_t> new_index(mesh.vertices.size(), 0);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    new_index[v] = next++;
    const Eigen::Vector3f& p = mesh.vertices[v];
    Eigen::Vector3d n = normal_sum[v];
    if (!(n.norm() > 0.0)) n = tsdfGradient(volume, p.cast<double>());
    if (!(n.norm() > 0.0)) n = Eigen::Vector3d::UnitZ();  // a flat spot of the field: any unit
    n.normalize();
    out.vertices_m.insert(out.vertices_m.end(), {p.x(), p.y(), p.z()});
    out.normals.insert(out.normals.end(), {float(n.x()), float(n.y()), float(n.z())});
  }
  out.triangles.reserve(mesh.triangles.size() * 3);
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) out.triangles.push_back(new_index[std::size_t(t[k])]);
  return out;
}

}  // namespace apm::app::render
