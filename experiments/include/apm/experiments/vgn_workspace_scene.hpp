#pragma once
// VGN's two arrangements of objects on a plane, in our simulator: a table whose top is the plane,
// the workspace cube standing on it (vgn_data_config.hpp has the frames and every number).
//  - pile: objects dropped one at a time into a bin with random orientations, then the bin is
//    removed and the pile settles (VGN: generate_pile_scene);
//  - packed: upright objects at random yaws, each kept only if it touches nothing
//    (VGN: generate_packed_scene).
// Then, as VGN's remove_and_wait: settle, drop the objects whose origin left the workspace cube,
// until none leaves. Every draw comes from the given Rng.
#include <Eigen/Core>

#include "apm/core/random.hpp"
#include "apm/experiments/vgn_data_config.hpp"
#include "apm/sim/scene.hpp"

namespace apm::experiments {

struct VgnWorkspaceScene {
  sim::Scene scene;  // world frame; target_index is 0 and meaningless (each grasp names its own)
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // workspace corner in the world
  int objects_drawn = 0;    // before any was rejected or left the workspace
  bool rested = true;       // every final settle round ended at rest, not by its timeout (a
                            // pile's drops may time out: VGN moves on after 1 s as well)
};

// The table and the workspace origin alone (no objects).
VgnWorkspaceScene emptyVgnWorkspace(const VgnDataConfig& config);

// Throws std::invalid_argument for an invalid config or unknown object ids.
VgnWorkspaceScene makeVgnWorkspaceScene(const VgnDataConfig& config, VgnSceneKind kind,
                                        core::Rng& rng,
                                        const sim::ObjectCatalog& catalog = sim::ycbCatalog());

}  // namespace apm::experiments
