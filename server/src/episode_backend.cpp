#include "apm/server/episode_backend.hpp"

namespace apm::server {

// A backend that lists no parameters: requests may set none (params and judge stay empty).
nlohmann::json EpisodeBackend::defaults() const {
  nlohmann::json by_policy = nlohmann::json::object();
  for (const std::string& name : policies()) by_policy[name] = {{"params", nlohmann::json::array()}};
  return {{"policies", by_policy},
          {"criteria", nlohmann::json::array()},
          {"judge", {{"params", nlohmann::json::array()}}}};
}

}  // namespace apm::server
