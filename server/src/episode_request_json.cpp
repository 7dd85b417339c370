#include "apm/server/episode_backend.hpp"

namespace apm::server {

nlohmann::json toJson(const EpisodeRequest& request) {
  nlohmann::json j{{"scene", request.scene},
                   {"policy", request.policy},
                   {"criterion", request.criterion},
                   {"seed", request.seed}};
  if (request.target) j["target"] = {{"min_m", request.target->min_m}, {"max_m", request.target->max_m}};
  return j;
}

}  // namespace apm::server
