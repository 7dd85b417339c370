#include "apm/server/api_error.hpp"

#include <nlohmann/json.hpp>

#include "apm/server/utf8.hpp"

namespace apm::server {

// Messages and fields may quote what a client sent: sanitised here, whoever built them.
std::string errorBody(const std::string& code, const std::string& message,
                      const std::string& field) {
  nlohmann::json e{{"code", sanitizeUtf8(code)}, {"message", sanitizeUtf8(message)}};
  if (!field.empty()) e["field"] = sanitizeUtf8(field);
  return dumpJson(nlohmann::json{{"error", e}});
}

}  // namespace apm::server
