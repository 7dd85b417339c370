#include "apm/experiments/vgn_scene_data.hpp"

#include <algorithm>
#include <stdexcept>

#include "apm/core/surface_extraction.hpp"
#include "apm/experiments/vgn_grasp_labelling.hpp"
#include "apm/core/vgn_grid.hpp"
#include "apm/experiments/vgn_observation.hpp"

namespace apm::experiments {

std::uint64_t vgnSceneSeed(std::uint64_t run_seed, std::uint64_t scene_index) {
  // Two rounds of splitmix64's finaliser over (seed, index): nearby pairs give unrelated seeds.
  const auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(run_seed + 0x9e3779b97f4a7c15ULL) ^ (scene_index + 0x632be59bd9b4e019ULL));
}

int VgnSceneData::positives() const {
  return static_cast<int>(std::count_if(grasps.begin(), grasps.end(),
                                        [](const VgnGraspSample& g) { return g.label; }));
}

VgnSceneData generateVgnScene(const VgnDataConfig& config, VgnSceneKind kind,
                              std::uint64_t run_seed, std::uint64_t scene_index,
                              sim::DepthRenderer& renderer, const sim::ObjectCatalog& catalog) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnDataConfig: " + e);
  VgnSceneData out;
  out.scene_index = scene_index;
  out.scene_seed = vgnSceneSeed(run_seed, scene_index);
  out.kind = kind;
  core::Rng rng(out.scene_seed);
  core::PointCloud cloud;
  while (out.attempts < config.max_scene_attempts && cloud.empty()) {
    ++out.attempts;
    out.workspace = makeVgnWorkspaceScene(config, kind, rng, catalog);
    out.views_T_W_C = drawVgnViews(config, out.workspace.origin_W, rng);
    const VgnObservation obs =
        observeVgnScene(config, out.workspace, out.views_T_W_C, renderer, catalog);
    out.grid = core::vgnGrid(obs.grid);
    cloud = cropVgnCloud(config, out.workspace, core::extractSurfacePoints(obs.fine));
    if (out.workspace.scene.objects.empty()) cloud = {};  // nothing to grasp: draw again
  }
  out.cloud_points = cloud.points.size();
  out.grasps = sampleVgnGrasps(config, out.workspace, cloud, rng, catalog);
  return out;
}

}  // namespace apm::experiments
