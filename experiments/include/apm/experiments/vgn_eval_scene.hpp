#pragma once
// One evaluation scene: the generator's workspace scene (vgn_workspace_scene.hpp) and a fixed
// number of views drawn as the generator draws them (vgn_observation.hpp), everything from one
// Rng seeded with vgnSceneSeed(run seed, index). A scene that lost every object is drawn again
// from the same stream (the generator does so too), up to max_scene_attempts times; the last
// draw is kept either way.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_data_run.hpp"
#include "apm/experiments/vgn_workspace_scene.hpp"

namespace apm::experiments {

struct VgnEvalScene {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;          // vgnSceneSeed(run seed, index)
  VgnSceneKind kind = VgnSceneKind::Pile;
  int attempts = 0;                // draws until some object stayed in the workspace
  VgnWorkspaceScene workspace;     // settled
  std::vector<Eigen::Isometry3d> views_T_W_C;
};

// Throws std::invalid_argument for a bad config or a negative view count.
[[nodiscard]] VgnEvalScene makeVgnEvalScene(const VgnDataConfig& config, VgnKindChoice kind,
                                            std::uint64_t run_seed, std::uint64_t index,
                                            int view_count,
                                            const sim::ObjectCatalog& catalog = sim::ycbCatalog());

}  // namespace apm::experiments
