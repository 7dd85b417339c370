#include "sim_robot.hpp"

#include <stdexcept>

#include "apm/sim/scene_generator.hpp"

namespace apm::experiments {
namespace {

const robot::TiagoModel& checkedModel(const std::shared_ptr<const robot::TiagoModel>& model) {
  if (!model) throw std::invalid_argument("SimRobot: no robot model");
  return *model;
}

}  // namespace

SimRobot::SimRobot(std::shared_ptr<const robot::TiagoModel> model,
                   std::shared_ptr<const robot::ReachabilityMap> reachability, sim::Scene scene,
                   const robot::HeadBaseState& start, std::uint64_t seed, SimRobotConfig config)
    : model_(std::move(model)),
      reachability_(std::move(reachability)),
      scene_(std::move(scene)),
      config_(std::move(config)),
      renderer_(config_.camera),
      motion_(checkedModel(model_), config_.motion),
      state_(start),
      // Own streams per purpose, derived from the episode seed.
      grasp_rng_(seed ^ 0x6772617370ULL),  // "grasp"
      noise_rng_(seed ^ 0x6e6f697365ULL) {  // "noise"
  if (const auto err = config_.grasp.validate(); !err.empty())
    throw std::invalid_argument("SimRobot: grasp: " + err);
  renderer_.setScene(sim::sceneWorldMesh(scene_));
}

core::Observation SimRobot::observe() {
  core::Observation obs;
  obs.base = state_.base;
  obs.T_W_C = motion_.cameraPose(state_);
  obs.intrinsics = config_.camera.intrinsics;
  obs.depth = renderer_.render(obs.T_W_C);
  obs.stamp_s = time_s_;
  if (config_.depth_noise.enabled) sim::applyDepthNoise(obs.depth, config_.depth_noise, noise_rng_);
  return obs;
}

core::MotionReport SimRobot::moveBase(const core::Pose2& base_W, const Eigen::Vector3d& look_at_W) {
  if (stopped()) return {core::MotionStatus::Stopped, 0.0, "stopped before the motion"};
  const MotionResult moved = motion_.moveTo(state_, base_W, look_at_W);
  state_ = moved.state;
  time_s_ += moved.time_s;
  return {moved.arrived ? core::MotionStatus::Arrived : core::MotionStatus::NotArrived,
          moved.base_distance_m, moved.detail};
}

core::GraspReport SimRobot::executeGrasp(const core::Pose2& base_W, const core::Grasp& grasp_W) {
  if (stopped()) {
    const core::GraspVerdict halted{core::GraspOutcome::Stopped, "stopped before the grasp"};
    return {halted, halted, 0.0};
  }
  // The base turns (holonomic: and steps) to the pose the policy activates the arm from; its yaw
  // is the one that reaches best, not the one facing the target, so the base is placed directly
  // rather than through the camera controller (which faces the target).
  const double moved_m = (base_W.position() - state_.base.position()).norm();
  state_.base = base_W;
  core::GraspReport report = experiments::executeGrasp(model_, reachability_.get(), scene_,
                                                       state_.base, grasp_W, grasp_rng_,
                                                       config_.grasp);
  report.base_distance_m = moved_m;
  return report;
}

}  // namespace apm::experiments
