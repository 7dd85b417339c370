#pragma once
// GET /api/defaults: every parameter a request may set, with its default and range, and its part
// of the OpenAPI document.
#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"

namespace apm::server {

void addDefaultsRoutes(Router& router, const ApiContext& context);
// Adds the defaults path to the document's "paths" object.
void documentDefaultsRoutes(nlohmann::json& paths);

}  // namespace apm::server
