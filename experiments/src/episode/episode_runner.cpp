#include "apm/experiments/episode_runner.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "apm/experiments/build_commit.hpp"
#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/episode_loop.hpp"
#include "apm/experiments/first_view.hpp"
#include "apm/experiments/judge_config_json.hpp"
#include "apm/io/config_json.hpp"
#include "apm/robot/reachability_map.hpp"
#include "apm/robot/tiago_executability.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/robot/tiago_reachability.hpp"
#include "apm/sim/scene_generator.hpp"
#include "episode_config_json.hpp"
#include "policy_factory.hpp"
#include "robot_motion.hpp"
#include "sim_robot.hpp"

namespace apm::experiments {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The start pose: start_distance_m from the rough target along the generator's start bearing,
// facing the target (the generator puts the table 2 m from the start; the target sits on it).
core::Pose2 startPose(const core::Aabb& rough_W, const sim::Scene& scene, double distance_m) {
  const Eigen::Vector2d target = rough_W.center().head<2>();
  Eigen::Vector2d away = scene.robot_start.position() - target;
  if (away.norm() < 1e-9) away = Eigen::Vector2d::UnitX();
  const Eigen::Vector2d p = target + distance_m * away.normalized();
  return {p.x(), p.y(), std::atan2(-away.y(), -away.x())};
}

// A rough target an episode can start from (the start pose and the head aim at its centre).
void checkRoughTarget(const core::Aabb& rough_W) {
  if (!rough_W.min_m.allFinite() || !rough_W.max_m.allFinite() ||
      !(rough_W.min_m.array() <= rough_W.max_m.array()).all())
    throw std::invalid_argument("rough target: min_m must be finite and <= max_m on every axis");
}

// The simulated robot of an episode of a runner with `config`, before the judge's overrides.
SimRobotConfig robotConfigOf(const EpisodeRunnerConfig& config) {
  SimRobotConfig robot;
  robot.grasp.arm_planner.time_budget_s = config.arm_plan_budget_s;
  robot.depth_noise = config.depth_noise;
  return robot;
}

// At rest at the start pose with the head on the rough target, as `motion` rests.
FirstView firstViewOf(const robot::TiagoModel& model, const sim::Scene& scene,
                      const core::Aabb& rough_W, double start_distance_m,
                      const RobotMotionConfig& motion_config) {
  const RobotMotion motion(model, motion_config);
  FirstView view;
  view.head = motion.restingState(startPose(rough_W, scene, start_distance_m), rough_W.center());
  view.T_W_C = motion.cameraPose(view.head);
  return view;
}

// The judge's overrides over its configuration; errors name "judge.<field>".
void applyJudgeOverrides(const nlohmann::json& judge, sim::GraspJudgeConfig& config) {
  if (judge.is_null() || (judge.is_object() && judge.empty())) return;
  if (!judge.is_object()) throw OverrideError("judge", "judge must be an object");
  try {
    fromJson(judge, config, "judge");
  } catch (const std::runtime_error& e) {
    throw OverrideError::fromReader(e.what(), "judge");
  } catch (const std::invalid_argument& e) {
    throw OverrideError::fromReader(e.what(), "judge");
  }
}

// The view budget the policy was built with (the setup's, which params may set).
int checkedViewBudget(int max_views) {
  if (max_views < 1 || max_views > 1000)
    throw OverrideError("params.max_views", "params.max_views: max_views must be in [1, 1000]");
  return max_views;
}

// What an attempt's (arm, base yaw) candidates are: the authors' baselines take the left arm at
// the base's own yaw unless the setup ranks them; ActPerMoMa always ranks by the map.
ArmCandidates armCandidatesFor(const EpisodeSpec& spec) {
  if (isActPerMoMaPolicy(spec.policy)) return ArmCandidates::RankedByReachability;
  switch (resolvedSetup(spec).baseline_arms) {
    case BaselineArms::Ranked: return ArmCandidates::RankedByReachability;
    case BaselineArms::LocalYaw: return ArmCandidates::LeftArmNearOwnYaw;
    case BaselineArms::Reference: break;
  }
  return ArmCandidates::LeftArmOwnYawFirst;
}

}  // namespace

OverrideError::OverrideError(std::string field, const std::string& message)
    : std::invalid_argument(message), field_(std::move(field)) {}

OverrideError OverrideError::fromReader(const std::string& message, const std::string& context) {
  const std::size_t colon = message.find(": ");
  std::string field = colon == std::string::npos ? context : message.substr(0, colon);
  const bool under_context =
      field == context || (field.size() > context.size() && field.rfind(context + ".", 0) == 0);
  if (!under_context || field.find(' ') != std::string::npos) field = context;
  return OverrideError(std::move(field), message);
}

std::string EpisodeRunnerConfig::validate() const {
  std::string err;
  if (!(start_distance_m >= 0.5 && start_distance_m <= 5.0))
    err += "start_distance_m must be in [0.5, 5]; ";
  if (!(back_off_m >= 0.0 && back_off_m <= 2.0)) err += "back_off_m must be in [0, 2]; ";
  if (const auto e = scene.validate(); !e.empty()) err += "scene: " + e;
  if (!(arm_plan_budget_s > 0.0 && arm_plan_budget_s <= 60.0))
    err += "arm_plan_budget_s must be in (0, 60]; ";
  return err;
}

FirstView firstView(const robot::TiagoModel& model, const sim::Scene& scene,
                    const core::Aabb& rough_W, const EpisodeRunnerConfig& config) {
  if (const auto err = config.validate(); !err.empty())
    throw std::invalid_argument("EpisodeRunnerConfig: " + err);
  checkRoughTarget(rough_W);
  return firstViewOf(model, scene, rough_W, config.start_distance_m, robotConfigOf(config).motion);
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
  const std::unique_ptr<EpisodeSession> session = open(scene, spec);
  session->runToEnd(log);
  return session->result();
}

struct EpisodeSession::Impl {
  core::Aabb rough_W;
  EpisodeSpec spec;
  std::string config_json;
  BuiltPolicy built;
  std::unique_ptr<SimRobot> robot;
  std::unique_ptr<EpisodeLoop> loop;
  double busy_s = 0.0;  // setup and steps
};

EpisodeSession::EpisodeSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EpisodeSession::~EpisodeSession() = default;

bool EpisodeSession::step(core::StepSnapshot* snapshot) {
  const auto t0 = Clock::now();
  const bool stepped = impl_->loop->step(snapshot);
  impl_->busy_s += secondsSince(t0);
  return stepped;
}

void EpisodeSession::runToEnd(EpisodeLog* log) {
  core::StepSnapshot snap;
  while (step(log ? &snap : nullptr))
    if (log) log->steps.push_back(snap);
}

void EpisodeSession::stop() { impl_->loop->stop(); }
bool EpisodeSession::finished() const { return impl_->loop->finished(); }
bool EpisodeSession::stoppedByUser() const { return impl_->loop->stoppedByUser(); }
const core::Aabb& EpisodeSession::roughTarget() const { return impl_->rough_W; }

EpisodeResult EpisodeSession::result() const {
  EpisodeResult r = impl_->loop->result();
  r.spec = impl_->spec;
  r.config_json = impl_->config_json;
  r.wall_s = impl_->busy_s;
  return r;
}

std::unique_ptr<EpisodeSession> EpisodeRunner::open(
    const sim::Scene& scene, const EpisodeSpec& spec,
    const std::optional<core::Aabb>& rough_target_W,
    const EpisodeConfigOverrides& overrides) const {
  const auto t_setup = Clock::now();
  auto s = std::make_unique<EpisodeSession::Impl>();
  s->spec = spec;
  s->rough_W = rough_target_W.value_or(scene.target_rough_box);
  checkRoughTarget(s->rough_W);
  const Eigen::Vector3d target_W = s->rough_W.center();

  std::shared_ptr<const core::ReachabilitySource> reach;
  if (reachability_) reach = std::make_shared<robot::TiagoReachability>(reachability_);
  // Grasps count as executable only with an arm clear of what the robot observed.
  const auto exec = std::make_shared<robot::TiagoExecutability>(model_, reachability_);
  s->built = makePolicy(spec, s->rough_W, reach, exec, overrides.policy, config_.models_dir);
  s->spec.detector = s->built.detector;  // params.detector may choose another than the spec
  const int max_views = checkedViewBudget(s->built.max_views);

  SimRobotConfig robot_config = robotConfigOf(config_);
  robot_config.grasp.arm_candidates = armCandidatesFor(spec);
  applyJudgeOverrides(overrides.judge, robot_config.grasp.judge);
  nlohmann::json runner_json = toJson(config_);
  runner_json["max_views"] = max_views;
  s->config_json = nlohmann::json{{"commit", buildCommit()},
                                  {"preset", toString(spec.preset)},
                                  {"setup", toJson(resolvedSetup(spec))},
                                  {"runner", runner_json},
                                  {"camera", io::toJson(robot_config.camera)},
                                  {"motion", toJson(robot_config.motion)},
                                  {"grasp_execution", toJson(robot_config.grasp)},
                                  {"policy", s->built.config}}
                       .dump();
  const FirstView first = firstViewOf(*model_, scene, s->rough_W, config_.start_distance_m,
                                      robot_config.motion);
  s->robot = std::make_unique<SimRobot>(model_, reachability_, scene, first.head, spec.seed,
                                        robot_config);
  s->loop = std::make_unique<EpisodeLoop>(
      *s->robot, *s->built.policy, target_W,
      EpisodeLoopConfig{max_views, config_.back_off_m, spec.criterion});
  s->busy_s = secondsSince(t_setup);
  return std::make_unique<EpisodeSession>(std::move(s));
}

}  // namespace apm::experiments
