#pragma once
// Request bodies are outside input: parsed strictly, every error an ApiError naming the field.
// 400 for malformed JSON, a body that is not an object, an unknown field or a wrong type; 422 for
// a value out of range.
#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace apm::server {

// The body as a JSON object whose fields are all in `known`.
[[nodiscard]] nlohmann::json parseBodyObject(const std::string& body,
                                             std::initializer_list<const char*> known);

[[nodiscard]] std::string requiredString(const nlohmann::json& object, const char* field);
// An integer in [lo, hi].
[[nodiscard]] std::int64_t requiredInteger(const nlohmann::json& object, const char* field,
                                           std::int64_t lo, std::int64_t hi);

}  // namespace apm::server
