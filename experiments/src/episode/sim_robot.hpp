#pragma once
// The internal simulator behind the robot port: a rendered (optionally noisy) depth image from the
// head camera, the bounded base/torso/head controller for moves (robot_motion), and for grasps the
// arm planner and the Bullet judge against the scene's truth (grasp_execution). Its random streams
// derive from the episode seed, so the same seed gives the same episode bit for bit.
// The simulator computes each command at once, so stop() takes effect at the next command.
#include <atomic>
#include <cstdint>
#include <memory>

#include "apm/core/camera.hpp"
#include "apm/core/random.hpp"
#include "apm/core/robot_port.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene.hpp"
#include "grasp_execution.hpp"
#include "robot_motion.hpp"

namespace apm::experiments {

struct SimRobotConfig {
  core::CameraConfig camera;          // the reference's 320x240 head camera
  RobotMotionConfig motion;
  GraspExecutionConfig grasp;
  sim::DepthNoiseConfig depth_noise;  // off: the reference renders noise-free depth
};

class SimRobot final : public core::RobotPort {
 public:
  // At rest in `start` (an episode's first view: episode_runner.hpp's firstView). The scene is
  // copied. Throws std::invalid_argument for a missing model or an invalid config.
  SimRobot(std::shared_ptr<const robot::TiagoModel> model,
           std::shared_ptr<const robot::ReachabilityMap> reachability, sim::Scene scene,
           const robot::HeadBaseState& start, std::uint64_t seed, SimRobotConfig config);

  [[nodiscard]] core::Observation observe() override;
  core::MotionReport moveBase(const core::Pose2& base_W, const Eigen::Vector3d& look_at_W) override;
  core::GraspReport executeGrasp(const core::Pose2& base_W, const core::Grasp& grasp_W) override;
  void stop() override { stopped_.store(true); }
  [[nodiscard]] bool stopped() const override { return stopped_.load(); }

 private:
  std::shared_ptr<const robot::TiagoModel> model_;
  std::shared_ptr<const robot::ReachabilityMap> reachability_;
  sim::Scene scene_;
  SimRobotConfig config_;
  sim::DepthRenderer renderer_;
  RobotMotion motion_;
  robot::HeadBaseState state_;
  double time_s_ = 0.0;  // simulated time, the observations' stamp
  core::Rng grasp_rng_;
  core::Rng noise_rng_;
  std::atomic<bool> stopped_{false};
};

}  // namespace apm::experiments
