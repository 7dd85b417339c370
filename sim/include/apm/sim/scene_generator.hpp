#pragma once
// Random scenes as in the paper and the authors' code: a table 2 m from the robot at a random
// bearing, YCB objects standing on it inside a square, a floor obstacle in complex scenes (the
// config and its defaults: scene_gen_config.hpp). Every draw comes from one core::Rng seeded with
// config.seed, so the same config gives the same scene bit for bit.
#include <cstddef>

#include "apm/sim/object_model.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_gen_config.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace apm::sim {

// Throws std::invalid_argument for a bad config or unknown ids, std::runtime_error (naming the
// object, kind and seed) if placement fails within the attempt budgets.
Scene generateScene(const SceneGenConfig& config, const ObjectCatalog& catalog = ycbCatalog());

// Distance in xy from the robot start to an object's bounds centre (the target rule's measure).
double distanceFromStartXY(const Scene& scene, std::size_t i,
                           const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
