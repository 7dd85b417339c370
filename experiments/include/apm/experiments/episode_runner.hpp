#pragma once
// Episodes in the internal simulator: scene from the seed, robot 2 m from the rough target, the
// episode loop (episode_loop.hpp) over the simulated robot (a rendered depth image each step, the
// bounded base/head controller for moves, the arm planner and both success criteria for grasps).
// The runner holds what every episode shares (robot model, reachability map); run() and open()
// are const and thread-safe, so a sweep calls them from several threads at once.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/core/step_snapshot.hpp"
#include "apm/experiments/episode_result.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::robot {
class TiagoModel;
class ReachabilityMap;
}  // namespace apm::robot

namespace apm::experiments {

// The view budget is the episode's setup's (episode_setup.hpp: the preset's for the scene kind,
// a cell's override, params.max_views).
struct EpisodeRunnerConfig {
  double start_distance_m = 2.0;   // robot start from the rough target (paper III-A)
  double back_off_m = 0.5;         // after a failed grasp the base backs off this far (reference)
  double arm_plan_budget_s = 1.0;  // OMPL budget for the arm motion
  // Scenes for run(): every field but kind and seed, which come from the spec.
  sim::SceneGenConfig scene;
  sim::DepthNoiseConfig depth_noise;  // off: the reference renders noise-free depth
  // Where the learnt detector's weights are looked for (apps' data paths: models/); empty: only
  // absolute paths and the working directory. A location, not a setting: not in the stored
  // config (the policy's vgn_detector.weights is, resolved).
  std::filesystem::path models_dir;
  [[nodiscard]] std::string validate() const;
};

// One episode's changes to the configuration it runs with, nested as in the result's config:
// `policy` over the policy's ("grasp_detector" for its detector's, "detector" and "vgn_detector"
// for the learnt one: policy_factory.hpp), after the spec's overrides;
// `judge` over the success judge's. Fields left out keep their value; empty (the default): the
// runner's configuration, bit for bit. The settings that make the same seed give the same
// episode (fixedPolicySettings) may not change.
struct EpisodeConfigOverrides {
  nlohmann::json policy = nlohmann::json::object();
  nlohmann::json judge = nlohmann::json::object();
};

// An override an episode cannot take: unknown, of the wrong type, fixed or out of range.
// field() names it as a request does: "params.<path>" (policy) or "judge.<path>".
class OverrideError : public std::invalid_argument {
 public:
  OverrideError(std::string field, const std::string& message);
  // From a strict config reader's error "<context>.<path>: what" (the field: the part before
  // ": "; `context` itself when the message names nothing under it).
  [[nodiscard]] static OverrideError fromReader(const std::string& message,
                                                const std::string& context);
  [[nodiscard]] const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

// A setting of a policy's configuration that an override may not change, and why.
struct FixedSetting {
  std::string path;    // dotted, as nested in the policy's config JSON
  std::string reason;  // "fixed so that the same seed gives the same episode", ...
};
// Throws nothing; an unknown policy has the settings every policy has.
[[nodiscard]] std::vector<FixedSetting> fixedPolicySettings(const std::string& policy);

// The policy's configuration as an episode of a runner with `config` runs it without overrides
// (the result's config "policy"; Random's seed as for episode seed 0; the geometric detector;
// the reference preset's setup for simple scenes unless `spec` is given).
// Throws std::invalid_argument for an unknown policy.
[[nodiscard]] nlohmann::json defaultPolicyConfig(const std::string& policy,
                                                 const EpisodeRunnerConfig& config = {});
[[nodiscard]] nlohmann::json defaultPolicyConfig(const EpisodeSpec& spec,
                                                 const EpisodeRunnerConfig& config = {});
// The "vgn_detector" object a policy's config has with detector vgn, for its defaults, without
// loading the weights: "weights" the shipped file's path under models_dir (relative when
// empty), "weights_digest" empty, the network's kernel "best".
[[nodiscard]] nlohmann::json defaultVgnDetectorJson(const std::filesystem::path& models_dir = {});

// What an episode did step by step, for logs, the server's stream and tests.
struct EpisodeLog {
  std::vector<core::StepSnapshot> steps;
};

// One episode, stepped by its owner (the server steps manual episodes) or run to the end. Not
// thread-safe except stop(), which may come from any thread.
class EpisodeSession {
 public:
  struct Impl;
  explicit EpisodeSession(std::unique_ptr<Impl> impl);
  ~EpisodeSession();
  EpisodeSession(const EpisodeSession&) = delete;
  EpisodeSession& operator=(const EpisodeSession&) = delete;

  // One planning step; false once the episode has ended. `snapshot`: what the step saw.
  bool step(core::StepSnapshot* snapshot = nullptr);
  // Steps to the end, appending each step's snapshot to `log` if given.
  void runToEnd(EpisodeLog* log = nullptr);
  // Halts the robot; the episode ends before its next command.
  void stop();
  [[nodiscard]] bool finished() const;
  [[nodiscard]] bool stoppedByUser() const;
  // The episode so far (final once finished()): spec, outcome, metrics, attempts, the full
  // configuration and the commit; wall_s counts setup and steps, not time between steps.
  [[nodiscard]] EpisodeResult result() const;
  // The rough target the policy was given.
  [[nodiscard]] const core::Aabb& roughTarget() const;

 private:
  std::unique_ptr<Impl> impl_;
};

class EpisodeRunner {
 public:
  EpisodeRunner(std::shared_ptr<const robot::TiagoModel> model,
                std::shared_ptr<const robot::ReachabilityMap> reachability,
                EpisodeRunnerConfig config = {});
  ~EpisodeRunner();

  // Throws std::invalid_argument for an unknown policy or an invalid override.
  [[nodiscard]] EpisodeResult run(const EpisodeSpec& spec, EpisodeLog* log = nullptr) const;
  // The same on a given scene (spec.scene_kind and spec.seed are recorded; the seed still drives
  // the policy's and the grasp's random streams).
  [[nodiscard]] EpisodeResult runScene(const sim::Scene& scene, const EpisodeSpec& spec,
                                       EpisodeLog* log = nullptr) const;
  // An episode on `scene`, ready to step. rough_target_W replaces the scene's rough target box
  // (a user's pick; the scene's target_index names the object the judge scores); `overrides`
  // change this episode's configuration (params.max_views is its view budget too). Throws
  // OverrideError for an override it cannot take, std::invalid_argument as run(), or for an empty
  // or non-finite rough target.
  [[nodiscard]] std::unique_ptr<EpisodeSession> open(
      const sim::Scene& scene, const EpisodeSpec& spec,
      const std::optional<core::Aabb>& rough_target_W = std::nullopt,
      const EpisodeConfigOverrides& overrides = {}) const;
  [[nodiscard]] const EpisodeRunnerConfig& config() const { return config_; }

 private:
  std::shared_ptr<const robot::TiagoModel> model_;
  std::shared_ptr<const robot::ReachabilityMap> reachability_;
  EpisodeRunnerConfig config_;
};

// The shape a sweep needs: spec in, result out, callable from several threads.
using EpisodeFunction = std::function<EpisodeResult(const EpisodeSpec&)>;

}  // namespace apm::experiments
