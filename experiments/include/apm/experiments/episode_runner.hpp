#pragma once
// One whole episode in the internal simulator: scene from the seed, robot 2 m from the rough
// target, policy steps executed by the bounded base/head controller with a fresh rendered depth
// image each step; a grasp is executed and scored by both success criteria (grasp_execution.hpp),
// and, as the reference, a failed one makes the policy forget the target, the base back off and
// the episode go on within its view budget.
// The runner holds what every episode shares (robot model, reachability map); run() is const and
// thread-safe, so a sweep calls it from several threads at once.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apm/core/step_snapshot.hpp"
#include "apm/experiments/episode_result.hpp"
#include "apm/sim/depth_noise.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::robot {
class TiagoModel;
class ReachabilityMap;
}  // namespace apm::robot

namespace apm::experiments {

struct EpisodeRunnerConfig {
  int max_views = 30;              // reference episode budget
  double start_distance_m = 2.0;   // robot start from the rough target (paper III-A)
  double back_off_m = 0.5;         // after a failed grasp the base backs off this far (reference)
  double arm_plan_budget_s = 1.0;  // OMPL budget for the arm motion
  // Scenes for run(): every field but kind and seed, which come from the spec.
  sim::SceneGenConfig scene;
  sim::DepthNoiseConfig depth_noise;  // off: the reference renders noise-free depth
  [[nodiscard]] std::string validate() const;
};

// What an episode did step by step, for logs, the server's stream and tests.
struct EpisodeLog {
  std::vector<core::StepSnapshot> steps;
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
  [[nodiscard]] const EpisodeRunnerConfig& config() const { return config_; }

 private:
  std::shared_ptr<const robot::TiagoModel> model_;
  std::shared_ptr<const robot::ReachabilityMap> reachability_;
  EpisodeRunnerConfig config_;
};

// The shape a sweep needs: spec in, result out, callable from several threads.
using EpisodeFunction = std::function<EpisodeResult(const EpisodeSpec&)>;

}  // namespace apm::experiments
