#include "apm/experiments/episode_runner.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "apm/core/random.hpp"
#include "apm/experiments/build_commit.hpp"
#include "apm/io/config_json.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_executability.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/robot/tiago_reachability.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene_generator.hpp"
#include "episode_config_json.hpp"
#include "grasp_execution.hpp"
#include "policy_factory.hpp"
#include "robot_motion.hpp"

namespace apm::experiments {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The start pose: start_distance_m from the rough target along the generator's start bearing,
// facing the target (the generator puts the table 2 m from the start; the target sits on it).
core::Pose2 startPose(const sim::Scene& scene, double distance_m) {
  const Eigen::Vector2d target = scene.target_rough_box.center().head<2>();
  Eigen::Vector2d away = scene.robot_start.position() - target;
  if (away.norm() < 1e-9) away = Eigen::Vector2d::UnitX();
  const Eigen::Vector2d p = target + distance_m * away.normalized();
  return {p.x(), p.y(), std::atan2(-away.y(), -away.x())};
}

// The reference after a failed grasp: the base moves back_off_m straight away from the target.
core::Pose2 backedOff(const core::Pose2& base, const Eigen::Vector3d& target_W, double back_off_m) {
  Eigen::Vector2d away = base.position() - target_W.head<2>();
  if (away.norm() < 1e-9) away = -Eigen::Vector2d(std::cos(base.yaw_rad), std::sin(base.yaw_rad));
  const Eigen::Vector2d p = base.position() + back_off_m * away.normalized();
  return {p.x(), p.y(), std::atan2(-away.y(), -away.x())};
}

}  // namespace

std::string EpisodeRunnerConfig::validate() const {
  std::string err;
  if (max_views < 1 || max_views > 1000) err += "max_views must be in [1, 1000]; ";
  if (!(start_distance_m >= 0.5 && start_distance_m <= 5.0))
    err += "start_distance_m must be in [0.5, 5]; ";
  if (!(back_off_m >= 0.0 && back_off_m <= 2.0)) err += "back_off_m must be in [0, 2]; ";
  if (const auto e = scene.validate(); !e.empty()) err += "scene: " + e;
  if (!(arm_plan_budget_s > 0.0 && arm_plan_budget_s <= 60.0))
    err += "arm_plan_budget_s must be in (0, 60]; ";
  return err;
}

EpisodeRunner::EpisodeRunner(std::shared_ptr<const robot::TiagoModel> model,
                             std::shared_ptr<const robot::ReachabilityMap> reachability,
                             EpisodeRunnerConfig config)
    : model_(std::move(model)), reachability_(std::move(reachability)), config_(config) {
  if (!model_) throw std::invalid_argument("EpisodeRunner: no robot model");
  if (const auto err = config_.validate(); !err.empty())
    throw std::invalid_argument("EpisodeRunnerConfig: " + err);
}

EpisodeRunner::~EpisodeRunner() = default;

EpisodeResult EpisodeRunner::run(const EpisodeSpec& spec, EpisodeLog* log) const {
  sim::SceneGenConfig scene_config = config_.scene;
  scene_config.kind = spec.scene_kind;
  scene_config.seed = spec.seed;
  return runScene(sim::generateScene(scene_config), spec, log);
}

EpisodeResult EpisodeRunner::runScene(const sim::Scene& scene, const EpisodeSpec& spec,
                                      EpisodeLog* log) const {
  const auto t_episode = Clock::now();
  EpisodeResult result;
  result.spec = spec;
  const core::Aabb& rough = scene.target_rough_box;
  const Eigen::Vector3d target_W = rough.center();

  std::shared_ptr<const core::ReachabilitySource> reach;
  if (reachability_) reach = std::make_shared<robot::TiagoReachability>(reachability_);
  // Grasps count as executable only with an arm clear of what the robot observed.
  const auto exec = std::make_shared<robot::TiagoExecutability>(model_, reachability_);
  BuiltPolicy built = makePolicy(spec, rough, reach, config_.max_views, exec);

  const core::CameraConfig camera;  // the reference's 320x240 head camera
  sim::DepthRenderer renderer(camera);
  renderer.setScene(sim::sceneWorldMesh(scene));
  const RobotMotionConfig motion_config;
  const RobotMotion motion(*model_, motion_config);
  GraspExecutionConfig grasp_config;
  grasp_config.arm_planner.time_budget_s = config_.arm_plan_budget_s;
  result.config_json = nlohmann::json{{"commit", buildCommit()},
                                      {"runner", toJson(config_)},
                                      {"camera", io::toJson(camera)},
                                      {"motion", toJson(motion_config)},
                                      {"grasp_execution", toJson(grasp_config)},
                                      {"policy", built.config}}
                           .dump();
  // Own streams per purpose, derived from the episode seed.
  core::Rng grasp_rng(spec.seed ^ 0x6772617370ULL);  // "grasp"
  core::Rng noise_rng(spec.seed ^ 0x6e6f697365ULL);  // "noise"

  robot::HeadBaseState state = motion.restingState(startPose(scene, config_.start_distance_m),
                                                   target_W);
  double plan_ms_sum = 0.0;
  bool finished = false;
  std::optional<CriterionVerdict> last_failure;  // the deciding criterion's, of executed attempts
  std::string end_reason;
  // One view per step, max_views in all: the policy aborts itself when its budget is spent, but
  // a grasp decided on the last view (an IK failure, a failed attempt) must not buy another.
  for (int step = 0; step < config_.max_views && !finished; ++step) {
    core::Observation obs;
    obs.base = state.base;
    obs.T_W_C = motion.cameraPose(state);
    obs.intrinsics = camera.intrinsics;
    obs.depth = renderer.render(obs.T_W_C);
    if (config_.depth_noise.enabled) sim::applyDepthNoise(obs.depth, config_.depth_noise, noise_rng);

    core::StepSnapshot snap;
    const core::Decision decision = built.policy->step(obs, snap);
    ++result.steps;
    ++result.views;
    plan_ms_sum += snap.timings.total_ms;
    result.plan_ms_max = std::max(result.plan_ms_max, snap.timings.total_ms);
    if (log) log->steps.push_back(snap);

    switch (decision.kind) {
      case core::DecisionKind::Move: {
        const MotionResult moved = motion.moveTo(state, decision.next_base_W, decision.look_at_W);
        result.base_distance_m += moved.base_distance_m;
        state = moved.state;
        break;
      }
      case core::DecisionKind::Grasp: {
        // The base turns (holonomic: and steps) to the pose the policy activates the arm from;
        // its yaw is the one that reaches best, not the one facing the target, so the base is
        // placed directly rather than through the camera controller (which faces the target).
        result.base_distance_m += (decision.next_base_W.position() - state.base.position()).norm();
        state.base = decision.next_base_W;
        const GraspExecutionResult executed = executeGrasp(
            model_, reachability_.get(), scene, state.base, decision.grasp, grasp_rng, grasp_config);
        result.attempts.push_back({step, decision.grasp.quality, executed.reference.outcome,
                                   executed.reference.detail, executed.physical.outcome,
                                   executed.physical.detail});
        const CriterionVerdict& decided = executed.by(spec.criterion);
        if (decided.outcome == EpisodeOutcome::Success) {
          result.outcome = decided.outcome;
          result.detail = decided.detail;
          finished = true;
        } else if (decided.outcome != EpisodeOutcome::NoIk) {
          // The reference after a failed grasp: forget the target's map, back off, go on. (After
          // an IK failure it simply goes on.)
          last_failure = decided;
          built.policy->forgetTarget();
          const MotionResult moved =
              motion.moveTo(state, backedOff(state.base, target_W, config_.back_off_m), target_W);
          result.base_distance_m += moved.base_distance_m;
          state = moved.state;
        }
        break;
      }
      case core::DecisionKind::Abort:
        end_reason = std::string("policy aborted: ") + core::toString(decision.abort_reason);
        finished = true;
        break;
    }
  }
  if (result.outcome != EpisodeOutcome::Success) {
    if (end_reason.empty()) end_reason = "view budget of " + std::to_string(config_.max_views) + " spent";
    // An episode whose executed grasp failed ended in grasp failure (GFR), whatever ended it.
    result.outcome = last_failure ? last_failure->outcome : EpisodeOutcome::Abort;
    result.detail = last_failure ? last_failure->detail + "; then " + end_reason : end_reason;
  }
  result.plan_ms_mean = result.steps ? plan_ms_sum / result.steps : 0.0;
  result.wall_s = secondsSince(t_episode);
  return result;
}

}  // namespace apm::experiments
