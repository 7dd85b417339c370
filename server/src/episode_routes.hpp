#pragma once
// The episode endpoints and their part of the OpenAPI document.
#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"

namespace apm::server {

void addEpisodeRoutes(Router& router, const ApiContext& context);
// Adds the episode paths to the document's "paths" object.
void documentEpisodeRoutes(nlohmann::json& paths);

}  // namespace apm::server
