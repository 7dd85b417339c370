#pragma once
// What the route files share: the seed range, the JSON reply, and the OpenAPI fragments every
// path repeats (an error response, a JSON response by schema, the {id} path parameter).
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/server/router.hpp"

namespace apm::server {

inline constexpr std::int64_t kMaxSeed = (std::int64_t{1} << 53) - 1;  // exact in a JSON double

inline Response jsonReply(int status, const nlohmann::json& body) {
  return {status, "application/json", body.dump()};
}

inline nlohmann::json jsonResponseDoc(const std::string& description, const std::string& schema_ref) {
  return {{"description", description},
          {"content", {{"application/json", {{"schema", {{"$ref", schema_ref}}}}}}}};
}

inline nlohmann::json errorResponseDoc(const std::string& description) {
  return jsonResponseDoc(description, "#/components/schemas/Error");
}

inline nlohmann::json idPathParameterDoc() {
  return nlohmann::json::array(
      {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}});
}

}  // namespace apm::server
