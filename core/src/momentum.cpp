#include "apm/core/momentum.hpp"

#include <cmath>
#include <stdexcept>

#include "apm/core/pose2.hpp"

namespace apm::core {

std::string MomentumConfig::validate() const {
  std::string err;
  if (!(grasp_mode_momentum >= 0.0)) err += "grasp_mode_momentum ";
  if (!(explore_momentum >= 0.0)) err += "explore_momentum ";
  if (!(deadlock_azimuth_rad >= 0.0)) err += "deadlock_azimuth_rad ";
  if (!(deadlock_min_progress_m >= 0.0)) err += "deadlock_min_progress_m ";
  return err;
}

double azimuthAround(const Eigen::Vector2d& p_W, const Eigen::Vector2d& target_W) {
  const Eigen::Vector2d d = p_W - target_W;
  return std::atan2(d.y(), d.x());
}

int turnDirection(std::span<const Eigen::Vector2d> path_W, const Eigen::Vector2d& robot_W,
                  const Eigen::Vector2d& target_W) {
  if (path_W.empty()) return -1;
  const Eigen::Vector2d& mid = path_W[path_W.size() / 2];
  const double change = wrapAngle(azimuthAround(mid, target_W) - azimuthAround(robot_W, target_W));
  return change > 0.0 ? 1 : -1;
}

MomentumSelector::MomentumSelector(const Config& config) : config_(config) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("MomentumConfig: " + err);
}

void MomentumSelector::reset() {
  last_direction_.reset();
  last_id_.reset();
  last_deadlock_ = false;
}

namespace {
// Best index among candidates passing keep (first on ties), -1 if none.
template <class Keep>
int argmax(std::span<const MomentumCandidate> c, const Keep& keep) {
  int best = -1;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (keep(c[i]) && (best < 0 || c[i].utility > c[static_cast<std::size_t>(best)].utility))
      best = static_cast<int>(i);
  return best;
}
}  // namespace

int MomentumSelector::select(std::span<const MomentumCandidate> candidates, double momentum,
                             double robot_azimuth_rad) {
  last_deadlock_ = false;
  int chosen = argmax(candidates, [](const MomentumCandidate&) { return true; });
  if (chosen < 0) return -1;
  const auto at = [&](int i) -> const MomentumCandidate& {
    return candidates[static_cast<std::size_t>(i)];
  };
  // Momentum: switching direction needs a margin over the best candidate keeping it.
  if (last_direction_ && at(chosen).direction != *last_direction_) {
    const int keep = *last_direction_;
    const int best_same =
        argmax(candidates, [keep](const MomentumCandidate& m) { return m.direction == keep; });
    if (best_same >= 0 && !(at(chosen).utility > at(best_same).utility + momentum))
      chosen = best_same;
  }
  // Deadlock guard: the same candidate again without progress is dropped.
  if (last_id_ && at(chosen).id == *last_id_ && candidates.size() > 1) {
    const double turned = std::abs(wrapAngle(robot_azimuth_rad - last_azimuth_rad_));
    const bool approached = config_.deadlock_min_progress_m > 0.0 &&
                            last_goal_distance_m_ - at(chosen).goal_distance_m >=
                                config_.deadlock_min_progress_m;
    if (turned < config_.deadlock_azimuth_rad && !approached) {
      const int dropped = at(chosen).id;
      chosen = argmax(candidates, [dropped](const MomentumCandidate& m) { return m.id != dropped; });
      last_deadlock_ = true;
    }
  }
  last_id_ = at(chosen).id;
  last_direction_ = at(chosen).direction;
  last_azimuth_rad_ = robot_azimuth_rad;
  last_goal_distance_m_ = at(chosen).goal_distance_m;
  return chosen;
}

}  // namespace apm::core
