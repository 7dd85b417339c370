#pragma once
// An episode's first view, public so that a preview of a scene (the server's, before any episode
// runs) shows what the first step will see; the episode runner starts every episode from it, so
// both come from one place. Part of apm_episode (it needs the robot model; apm_results does not).
#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/experiments/episode_runner.hpp"
#include "apm/robot/camera_velocity_controller.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/sim/scene.hpp"

namespace apm::experiments {

// Where an episode's first view stands and looks: the base start_distance_m from the rough
// target along the scene's start bearing, facing it; the torso at the motion's nominal height;
// the head pointed at the rough target's centre (a target out of the head's range keeps the
// clamped best effort). The runner starts every episode here, so a preview of a scene shows
// exactly what the first step will see.
struct FirstView {
  robot::HeadBaseState head;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();  // the head camera
};
// The first view of an episode of a runner with `config` on `scene`, given the rough target
// rough_W (the scene's target_rough_box unless a user picked another). Throws
// std::invalid_argument for an invalid config, or a rough target that is not finite or has
// min_m above max_m.
[[nodiscard]] FirstView firstView(const robot::TiagoModel& model, const sim::Scene& scene,
                                  const core::Aabb& rough_W,
                                  const EpisodeRunnerConfig& config = {});

}  // namespace apm::experiments
