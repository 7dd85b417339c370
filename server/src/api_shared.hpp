#pragma once
// What the route files share: the seed range, the JSON reply, and the OpenAPI fragments every
// path repeats (an error response, a JSON or PNG response by schema, the {id} path parameter).
#include <cstdint>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/router.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {

inline constexpr std::int64_t kMaxSeed = (std::int64_t{1} << 53) - 1;  // exact in a JSON double

// An integer query parameter: absent -> fallback; not an integer -> 400; outside [lo, hi] -> 422
// ("<name> must be in [lo, hi]"), the parameter named.
inline long long queryInteger(const Request& r, const char* name, long long fallback, long long lo,
                              long long hi) {
  const auto it = r.query.find(name);
  if (it == r.query.end()) return fallback;
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size())
    throw ApiError(400, "bad_request", std::string(name).append(" must be an integer"), name);
  if (v < lo || v > hi)
    throw ApiError(422, "out_of_range",
                   std::string(name).append(" must be in [").append(std::to_string(lo)).append(", ")
                       .append(std::to_string(hi)).append("]"),
                   name);
  return v;
}

inline Response jsonReply(int status, const nlohmann::json& body) {
  return {status, "application/json", dumpJson(body)};
}

inline nlohmann::json jsonResponseDoc(const std::string& description, const std::string& schema_ref) {
  return {{"description", description},
          {"content", {{"application/json", {{"schema", {{"$ref", schema_ref}}}}}}}};
}

// A component of the document: {"$ref": "#/components/schemas/<name>"}.
inline nlohmann::json schemaRef(const std::string& name) {
  return {{"$ref", "#/components/schemas/" + name}};
}

// A JSON answer by its schema, given inline.
inline nlohmann::json jsonSchemaResponseDoc(const std::string& description, const nlohmann::json& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

// A PNG answer.
inline nlohmann::json pngResponseDoc(const std::string& description) {
  return {{"description", description},
          {"content", {{"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}};
}

inline nlohmann::json errorResponseDoc(const std::string& description) {
  return jsonResponseDoc(description, "#/components/schemas/Error");
}

inline nlohmann::json idPathParameterDoc() {
  return nlohmann::json::array(
      {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}});
}

}  // namespace apm::server
