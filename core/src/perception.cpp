#include "apm/core/perception.hpp"

#include <chrono>
#include <numbers>
#include <stdexcept>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/top_grasp_filter.hpp"

namespace apm::core {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

NavigationMapConfig centredOn(NavigationMapConfig c, const Aabb& target_W) {
  c.centre_W = target_W.center().head<2>();
  return c;
}

const Aabb& checkedBox(const Aabb& box) {
  if (!box.min_m.allFinite() || !box.max_m.allFinite() ||
      !(box.min_m.array() < box.max_m.array()).all())
    throw std::invalid_argument("Perception: empty or non-finite rough target box");
  return box;
}

std::shared_ptr<const GraspDetector> defaultDetector() {
  return std::make_shared<AntipodalGraspDetector>(AntipodalGraspDetectorConfig{});
}

}  // namespace

std::string PerceptionConfig::validate() const {
  std::string err;
  if (auto e = tsdf.validate(); !e.empty()) err += "tsdf: " + e + " ";
  if (auto e = navigation.validate(); !e.empty()) err += "navigation: " + e + " ";
  if (auto e = stability.validate(); !e.empty()) err += "stability: " + e + " ";
  if (auto e = support_plane.validate(); !e.empty()) err += "support_plane: " + e + " ";
  if (!(base_free_radius_m >= 0.0)) err += "base_free_radius_m ";
  if (!(top_grasp_max_angle_rad >= 0.0 && top_grasp_max_angle_rad <= std::numbers::pi / 2.0))
    err += "top_grasp_max_angle_rad ";
  return err;
}

Perception::Perception(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector,
                       const Config& config)
    : config_(config),
      target_W_(checkedBox(rough_target_W)),
      detector_(detector ? std::move(detector) : defaultDetector()),
      tsdf_(config.tsdf, TsdfVolume::originForTarget(target_W_.center(), target_W_.min_m.z(),
                                                     config.tsdf.size_m)),
      navmap_(centredOn(config.navigation, target_W_)),
      support_(target_W_, config.support_plane),
      stability_(config.stability) {
  if (const std::string err = config.validate(); !err.empty())
    throw std::invalid_argument("PerceptionConfig: " + err);
}

double Perception::integrate(const Observation& obs) {
  const auto t0 = Clock::now();
  tsdf_.integrate(obs.depth, obs.intrinsics, obs.T_W_C);
  navmap_.integrate(obs.depth, obs.intrinsics, obs.T_W_C, config_.tsdf.num_threads);
  support_.integrate(obs.depth, obs.intrinsics, obs.T_W_C);
  if (config_.base_free_radius_m > 0.0)
    navmap_.markFree(obs.base.position(), config_.base_free_radius_m);
  ++views_integrated_;
  return msSince(t0);
}

GraspDetection Perception::detect() {
  const auto t0 = Clock::now();
  GraspDetection out;
  out.detected = withoutTopGrasps(detector_->detect(tsdf_, target_W_), config_.top_grasp_max_angle_rad);
  out.stable_grasps = stability_.update(out.detected);
  // Stable grasps are detected grasps (same voxel and pose): flag them.
  out.stable.assign(out.detected.size(), false);
  out.stable_to_detected.assign(out.stable_grasps.size(), -1);
  for (std::size_t k = 0; k < out.stable_grasps.size(); ++k) {
    const Grasp& s = out.stable_grasps[k];
    for (std::size_t i = 0; i < out.detected.size(); ++i)
      if (!out.stable[i] && out.detected[i].voxel == s.voxel &&
          out.detected[i].T_W_G.matrix() == s.T_W_G.matrix()) {
        out.stable[i] = true;
        out.stable_to_detected[k] = static_cast<int>(i);
        break;
      }
  }
  out.time_ms = msSince(t0);
  return out;
}

void Perception::resetTarget() {
  tsdf_.reset();
  stability_.reset();
}

void Perception::reset() {
  resetTarget();
  navmap_.reset();
  support_.reset();
  views_integrated_ = 0;
}

}  // namespace apm::core
