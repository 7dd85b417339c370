#include "apm/experiments/vgn_eval_scene.hpp"

#include <stdexcept>

#include "apm/experiments/vgn_observation.hpp"
#include "apm/experiments/vgn_scene_data.hpp"

namespace apm::experiments {

VgnEvalScene makeVgnEvalScene(const VgnDataConfig& config, VgnKindChoice kind,
                              std::uint64_t run_seed, std::uint64_t index, int view_count,
                              const sim::ObjectCatalog& catalog) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnDataConfig: " + e);
  if (view_count < 0) throw std::invalid_argument("view_count must be >= 0");
  VgnEvalScene out;
  out.index = index;
  out.seed = vgnSceneSeed(run_seed, index);
  out.kind = vgnKindOfScene(kind, index);
  core::Rng rng(out.seed);
  do {
    ++out.attempts;
    out.workspace = makeVgnWorkspaceScene(config, out.kind, rng, catalog);
  } while (out.workspace.scene.objects.empty() && out.attempts < config.max_scene_attempts);
  out.views_T_W_C = drawVgnViewsOfCount(config, out.workspace.origin_W, view_count, rng);
  return out;
}

}  // namespace apm::experiments
