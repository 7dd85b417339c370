#include "apm/server/api_error.hpp"

#include <nlohmann/json.hpp>

namespace apm::server {

std::string errorBody(const std::string& code, const std::string& message,
                      const std::string& field) {
  nlohmann::json e{{"code", code}, {"message", message}};
  if (!field.empty()) e["field"] = field;
  return nlohmann::json{{"error", e}}.dump();
}

}  // namespace apm::server
