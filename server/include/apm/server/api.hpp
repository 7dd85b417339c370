#pragma once
// The REST API's routes and its OpenAPI 3 document. The document is written beside the routes
// and a test checks that the two list the same (method, path) pairs.
#include <memory>

#include <nlohmann/json.hpp>

#include "apm/server/router.hpp"

namespace apm::server {

struct ApiInfo {
  std::string version;  // the project's
  std::string commit;   // the build's
};

// GET /api/health, GET /api/openapi.json; later issues add scenes, episodes and sweeps here.
[[nodiscard]] std::shared_ptr<Router> makeApiRouter(const ApiInfo& info);

[[nodiscard]] nlohmann::json openApiDocument(const ApiInfo& info);

}  // namespace apm::server
