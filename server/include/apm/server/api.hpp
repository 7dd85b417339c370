#pragma once
// The REST API's routes, its OpenAPI 3.1 document and the WebSocket's AsyncAPI document. The
// OpenAPI document is written beside the routes and a test checks that the two list the same
// (method, path) pairs.
#include <memory>

#include <nlohmann/json.hpp>

#include "apm/server/episode_manager.hpp"
#include "apm/server/router.hpp"
#include "apm/server/scene_preview.hpp"
#include "apm/server/scene_registry.hpp"
#include "apm/server/server_store.hpp"
#include "apm/server/step_renderer.hpp"
#include "apm/server/sweep_manager.hpp"

namespace apm::server {

struct ApiInfo {
  std::string version;  // the project's
  std::string commit;   // the build's
};

struct ApiContext {
  ApiInfo info;
  std::shared_ptr<SceneRegistry> scenes;      // required
  std::shared_ptr<EpisodeManager> episodes;   // required
  std::shared_ptr<SweepManager> sweeps;       // optional: without it the sweep routes are 501
  std::shared_ptr<ServerStore> store;         // optional: named (with its write errors) in health
  std::shared_ptr<StepRenderer> renderer;     // optional: without it the render route is 501
  std::shared_ptr<ScenePreview> preview;      // optional: without it the scene preview routes are 501
};

// GET /api/health, GET /api/openapi.json, scenes, episodes, sweeps and POST /api/stop.
// Throws std::invalid_argument without a scene registry or an episode manager.
[[nodiscard]] std::shared_ptr<Router> makeApiRouter(const ApiContext& context);

[[nodiscard]] nlohmann::json openApiDocument(const ApiInfo& info);

// The WebSocket /ws as an AsyncAPI 2.6.0 document (GET /api/asyncapi.json): the client's ops,
// every message the server pushes (payloads from schema/ws_messages.schema.json), render frames.
[[nodiscard]] nlohmann::json asyncApiDocument(const ApiInfo& info);

}  // namespace apm::server
