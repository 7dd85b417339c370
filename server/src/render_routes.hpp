#pragma once
// GET /api/episodes/{id}/render/{view}.png?w=&h=&step=: one step of an episode drawn by the
// StepRenderer port; GET /api/episodes/{id}/surface.json?step=: the target TSDF's surface after
// that step, {"episode", "step", "voxel_size_m", "vertices_m": [x, y, z, ...], "normals":
// [nx, ny, nz, ...], "triangles": [i, j, k, ...]}; and their part of the OpenAPI document.
#include <memory>

#include <nlohmann/json.hpp>

#include "apm/server/episode_manager.hpp"
#include "apm/server/router.hpp"
#include "apm/server/step_renderer.hpp"

namespace apm::server {

// The router captures whole path segments, so the route is .../render/{view} and {view} is
// "<name>.png". Without a renderer (a robot's server may have none) both answer 501. Throws
// std::invalid_argument without a manager.
void addRenderRoutes(Router& router, std::shared_ptr<EpisodeManager> episodes,
                     std::shared_ptr<StepRenderer> renderer);
// Adds both paths to the document's "paths" object.
void documentRenderRoutes(nlohmann::json& paths);

}  // namespace apm::server
