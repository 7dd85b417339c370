#include "apm/server/episode_backend.hpp"

namespace apm::server {
namespace {

nlohmann::json targetJson(const UserTarget& target) {
  if (const auto* box = std::get_if<TargetBox>(&target))
    return {{"min_m", box->min_m}, {"max_m", box->max_m}};
  return {{"point_m", std::get<TargetPoint>(target).point_m}};
}

}  // namespace

nlohmann::json toJson(const EpisodeRequest& request) {
  nlohmann::json j{{"scene", request.scene},
                   {"policy", request.policy},
                   {"criterion", request.criterion},
                   {"preset", request.preset},
                   {"seed", request.seed}};
  if (request.grasp_rule) j["grasp_rule"] = *request.grasp_rule;
  if (request.baseline_arms) j["baseline_arms"] = *request.baseline_arms;
  if (request.exec_check) j["exec_check"] = *request.exec_check;
  if (request.target) j["target"] = targetJson(*request.target);
  // Left out when empty, so a request without overrides is stored as it always was.
  if (!request.params.empty()) j["params"] = request.params;
  if (!request.judge.empty()) j["judge"] = request.judge;
  return j;
}

}  // namespace apm::server
