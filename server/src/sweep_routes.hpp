#pragma once
// The sweep endpoints and their part of the OpenAPI document. Without a sweep manager (a server
// over a real robot runs no sweeps) they answer 501.
#include <memory>

#include <nlohmann/json.hpp>

#include "apm/server/router.hpp"
#include "apm/server/sweep_manager.hpp"

namespace apm::server {

void addSweepRoutes(Router& router, std::shared_ptr<SweepManager> sweeps);
// Adds the sweep paths to the document's "paths" object.
void documentSweepRoutes(nlohmann::json& paths);

}  // namespace apm::server
