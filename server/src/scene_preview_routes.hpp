#pragma once
// A scene seen before any episode, drawn by the ScenePreview port, and their part of the OpenAPI
// document:
//   GET /api/scenes/{id}/geometry                 table, objects, obstacles, robot, head camera
//   GET /api/scenes/{id}/camera/{image}?w=&h=     {image}: color.png or depth.png
//   GET /api/scenes/{id}/pick?u=&v=&w=&h=         what that pixel of the camera picture shows
#include <memory>

#include <nlohmann/json.hpp>

#include "apm/server/router.hpp"
#include "apm/server/scene_preview.hpp"
#include "apm/server/scene_registry.hpp"

namespace apm::server {

// The router captures whole path segments, so {image} is "<name>.png". Without a preview (a
// robot's server may have none) the routes answer 501. Throws std::invalid_argument without a
// scene registry.
void addScenePreviewRoutes(Router& router, std::shared_ptr<SceneRegistry> scenes,
                           std::shared_ptr<ScenePreview> preview);
// Adds the three paths, their answers' schemas inline, to the document's "paths" object.
void documentScenePreviewRoutes(nlohmann::json& paths);

}  // namespace apm::server
