#pragma once
// Request bodies are outside input: parsed strictly with apm::json's reader, every error an
// ApiError naming the field. 400 for malformed JSON, a body that is not an object, an unknown or
// missing field or a wrong type; 422 for a value out of range.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "apm/json/json_error.hpp"
#include "apm/server/api_error.hpp"

namespace apm::server {

// The body as JSON (any value): 400 when it does not parse.
[[nodiscard]] nlohmann::json parseBody(const std::string& body);
// The body as a JSON object whose fields are all in `known`.
[[nodiscard]] nlohmann::json parseBodyObject(const std::string& body,
                                             std::initializer_list<const char*> known);

// `context` is where `object` sits in the body ("" for the body itself, "scene" for a nested
// object), so an error names the field's whole path: "scene.seed".
[[nodiscard]] std::string requiredString(const nlohmann::json& object, const char* field,
                                         const std::string& context = "");
// An integer in [lo, hi].
[[nodiscard]] std::int64_t requiredInteger(const nlohmann::json& object, const char* field,
                                           std::int64_t lo, std::int64_t hi,
                                           const std::string& context = "");

// The answer to a request whose reading failed: 422 for a value out of range, 400 for the other
// kinds, the field as the reader named it (paths relative to the body: "seed", "scene.kind";
// for JSON that does not parse, the value where it broke when known: a number too large for a
// double or a NaN).
[[nodiscard]] ApiError toApiError(const apm::json::JsonError& e);

// Runs `read`, which reads (part of) a request with apm::json's reader, turning its JsonError
// into the ApiError.
template <class F>
decltype(auto) readingRequest(F&& read) {
  try {
    return std::forward<F>(read)();
  } catch (const apm::json::JsonError& e) {
    throw toApiError(e);
  }
}

}  // namespace apm::server
