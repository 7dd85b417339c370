#pragma once
// The repository's schema/*.schema.json, compiled into the server (cmake/embed_schemas.cmake),
// and the same schemas as the API documents' components: one source for the documents, the
// UI's TypeScript types and the tests.
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apm::server {

struct EmbeddedSchema {
  std::string_view file;  // "episode_view.schema.json"
  std::string_view text;  // the file, verbatim
};

// Generated at build time from schema/.
std::span<const EmbeddedSchema> embeddedSchemas();

// Every embedded schema under its title ("EpisodeView", "StepSnapshot", "WsServerMessage"), for
// "#/components/schemas" of the OpenAPI and AsyncAPI documents: "$schema" and "$id" dropped, each
// "$ref" rewritten to point there ("step_snapshot.schema.json" -> "#/components/schemas/
// StepSnapshot", "#/$defs/pose" -> "#/components/schemas/StepSnapshot/$defs/pose").
nlohmann::json sharedSchemaComponents();

}  // namespace apm::server
