#pragma once
// The configs of an episode's simulator side as JSON, so a stored result names everything that
// shaped it (the planner configs have theirs in io/planner_config_json.hpp). Write-only: results
// are regenerated from their spec and these, never parsed back into a run.
#include <nlohmann/json.hpp>

#include "apm/experiments/episode_runner.hpp"
#include "apm/robot/arm_collision.hpp"
#include "apm/robot/arm_planner.hpp"
#include "apm/robot/camera_velocity_controller.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/sim/grasp_judge.hpp"
#include "apm/sim/grasp_judge_json.hpp"
#include "apm/sim/scene_generator.hpp"
#include "grasp_execution.hpp"
#include "robot_motion.hpp"

namespace apm::experiments {

[[nodiscard]] nlohmann::json toJson(const robot::IkConfig& c);
[[nodiscard]] nlohmann::json toJson(const robot::ArmPlannerConfig& c);
[[nodiscard]] nlohmann::json toJson(const robot::ArmCollisionConfig& c);
[[nodiscard]] nlohmann::json toJson(const robot::CameraVelocityControllerConfig& c);
[[nodiscard]] nlohmann::json toJson(const RobotMotionConfig& c);
using sim::toJson;  // the judge's, beside its config (grasp_judge_json.hpp)
[[nodiscard]] nlohmann::json toJson(const GraspExecutionConfig& c);
[[nodiscard]] nlohmann::json toJson(const sim::DepthNoiseConfig& c);
[[nodiscard]] nlohmann::json toJson(const sim::SceneGenConfig& c);
[[nodiscard]] nlohmann::json toJson(const EpisodeRunnerConfig& c);

}  // namespace apm::experiments
