#include "apm/server/request_json.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "apm/server/api_error.hpp"

namespace apm::server {

nlohmann::json parseBodyObject(const std::string& body, std::initializer_list<const char*> known) {
  nlohmann::json j = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw ApiError(400, "bad_request", "the body is not valid JSON");
  if (!j.is_object()) throw ApiError(400, "bad_request", "the body must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    const bool ok = std::any_of(known.begin(), known.end(),
                                [&key = key](const char* k) { return key == k; });
    if (!ok) throw ApiError(400, "bad_request", "unknown field '" + key + "'", key);
  }
  return j;
}

std::string requiredString(const nlohmann::json& object, const char* field) {
  const auto it = object.find(field);
  if (it == object.end())
    throw ApiError(400, "bad_request", std::string("missing field '") + field + "'", field);
  if (!it->is_string())
    throw ApiError(400, "bad_request", std::string(field) + " must be a string", field);
  return it->get<std::string>();
}

std::int64_t requiredInteger(const nlohmann::json& object, const char* field, std::int64_t lo,
                             std::int64_t hi) {
  const auto it = object.find(field);
  if (it == object.end())
    throw ApiError(400, "bad_request", std::string("missing field '") + field + "'", field);
  if (!it->is_number_integer())
    throw ApiError(400, "bad_request", std::string(field) + " must be an integer", field);
  // An unsigned value above int64's range is out of range, not a wrap-around.
  if (it->is_number_unsigned() &&
      it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw ApiError(422, "out_of_range",
                   std::string(field) + " must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]",
                   field);
  const std::int64_t v = it->get<std::int64_t>();
  if (v < lo || v > hi)
    throw ApiError(422, "out_of_range",
                   std::string(field) + " must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] (got " + std::to_string(v) + ")",
                   field);
  return v;
}

}  // namespace apm::server
