#pragma once
// What one episode is (policy, scene kind, seed, hyperparameter overrides) and how it ended, as
// plain values: the sweep, the SQLite store and the reports all read these and nothing else.
//
// Outcomes follow the paper's metrics (III-A): SR counts Success, AR counts Abort (no executable
// grasp within the view budget), GFR counts every other outcome (the episode ended in a grasp
// attempt that failed, with its reason).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "apm/experiments/episode_setup.hpp"
#include "apm/sim/scene.hpp"

namespace apm::experiments {

enum class EpisodeOutcome : std::uint8_t {
  Success,    // target lifted 5 cm with the gripper, fingers not fully closed
  Slipped,    // closed on the target but it did not come up with the gripper
  Collided,   // arm or gripper hits the scene along the approach (FCL, ground truth)
  Missed,     // the fingers closed fully: nothing (or not the target) between them
  NoIk,       // no arm configuration reaches the grasp from the chosen base pose
  NoArmPlan,  // IK exists but no collision-free arm motion within the budget
  Abort,      // no executable grasp within the view budget (or no path at all)
};
// "success", "slipped", "collided", "missed", "no_ik", "no_arm_plan", "abort".
[[nodiscard]] const char* toString(EpisodeOutcome outcome);
// Throws std::invalid_argument naming the string if unknown.
[[nodiscard]] EpisodeOutcome episodeOutcomeFromString(const std::string& name);
// Every outcome except Success and Abort: what GFR counts.
[[nodiscard]] bool isGraspFailure(EpisodeOutcome outcome);

// Which rule decides whether a grasp attempt succeeded (and so whether the episode ends or
// retries); every attempt is scored by both and both are stored.
enum class SuccessCriterion : std::uint8_t {
  Reference,  // the authors': IK without collisions, arm teleported, fingers not fully closed
  Physical,   // ours: planned arm motion, clear approach, target lifted with the gripper
};
// "reference", "physical".
[[nodiscard]] const char* toString(SuccessCriterion criterion);
// Throws std::invalid_argument naming the string if unknown.
[[nodiscard]] SuccessCriterion successCriterionFromString(const std::string& name);

// Which grasp detector the policy runs: the geometric antipodal one (the default) or the learnt
// VGN network (its weights from the policy params' vgn_detector.weights, else the shipped file).
enum class GraspDetectorKind : std::uint8_t { Geometric, Vgn };
// "geometric", "vgn".
[[nodiscard]] const char* toString(GraspDetectorKind detector);
// Throws std::invalid_argument naming the string if unknown.
[[nodiscard]] GraspDetectorKind graspDetectorFromString(const std::string& name);
[[nodiscard]] const std::vector<std::string>& graspDetectorNames();  // in enum order

// Hyperparameters a sweep may override (Table I) and the settings of the episode's setup a cell
// may override (episode_setup.hpp); unset keeps the policy's default or the preset's value.
struct PolicyOverrides {
  std::optional<double> quality_threshold;  // q_th (detector and stability)
  std::optional<int> stable_window;         // n_stab
  std::optional<double> ig_weight;          // w_IG
  std::optional<double> momentum;           // grasp-mode momentum (explore = half, as the reference)
  std::optional<int> max_views;             // the view budget
  std::optional<GraspRule> grasp_rule;
  std::optional<BaselineArms> baseline_arms;
  std::optional<bool> exec_check;           // ActPerMoMa's executability check
  std::optional<core::GraspChoice> grasp_choice;  // ActPerMoMa's executed grasp
  std::optional<bool> table_check;          // the open gripper kept above the table
  bool operator==(const PolicyOverrides&) const = default;
};

// Policy names: "naive", "random", "breyer", "actpermoma", "actpermoma_ig_only",
// "actpermoma_no_weights".
// In that order (the paper's table order, which the reports follow).
[[nodiscard]] const std::vector<std::string>& policyNames();
[[nodiscard]] bool isKnownPolicy(const std::string& name);

struct EpisodeSpec {
  std::string policy = "actpermoma";
  sim::SceneKind scene_kind = sim::SceneKind::Simple;
  std::uint64_t seed = 0;
  PolicyOverrides overrides;
  SuccessCriterion criterion = SuccessCriterion::Reference;  // the paper's column
  GraspDetectorKind detector = GraspDetectorKind::Geometric;
  Preset preset = Preset::Reference;  // the authors' experiment (Tables I and II)
  bool operator==(const EpisodeSpec&) const = default;
};
// The preset's setup for the spec's scene kind with the spec's overrides over it.
[[nodiscard]] EpisodeSetup resolvedSetup(const EpisodeSpec& spec);
// Empty when the spec can run: known policy, overrides finite and in range (q_th in [0, 1],
// n_stab >= 1, w_IG >= 0, momentum >= 0, max_views in [1, 1000], known enum values); otherwise
// what is wrong, naming the field.
[[nodiscard]] std::string validateEpisodeSpec(const EpisodeSpec& spec);

// A cell of a results table: the policy plus its overrides, e.g. "actpermoma",
// "actpermoma q=0.7", "actpermoma n_stab=5 w_ig=3 momentum=0" (fixed order, shortest decimals),
// then the setup's overrides ("views=40", "rule=side_only", "arms=ranked", "exec_check=on"),
// then " robot" for the robot preset (the reference one is the default), then " physical" when
// the physical criterion decides (the reference one is the default), then " vgn" for the learnt
// detector (the geometric one is the default): "actpermoma robot physical vgn".
[[nodiscard]] std::string cellLabel(const EpisodeSpec& spec);

// One executed grasp (an IK failure under the deciding criterion included), scored by both
// criteria.
struct GraspAttempt {
  int step = 0;              // the planning step that decided to grasp
  double quality = 0.0;      // the grasp's detector quality
  EpisodeOutcome reference = EpisodeOutcome::NoIk;
  std::string reference_detail;
  EpisodeOutcome physical = EpisodeOutcome::NoIk;
  std::string physical_detail;
  [[nodiscard]] EpisodeOutcome by(SuccessCriterion c) const {
    return c == SuccessCriterion::Reference ? reference : physical;
  }
  bool operator==(const GraspAttempt&) const = default;
};

struct EpisodeResult {
  EpisodeSpec spec;
  EpisodeOutcome outcome = EpisodeOutcome::Abort;
  std::string detail;           // why, in words (abort reason, judge's finding, planner status)
  int views = 0;                // v_total: depth images integrated
  double base_distance_m = 0.0; // d_total: path length driven by the base
  int steps = 0;                // planning steps
  // Every grasp the policy decided, in order. The outcome is the deciding criterion's: success at
  // the first attempt it calls a success; abort when none was executed (no attempt, or IK
  // failures only: the episode went on after those); otherwise the last executed attempt's failure.
  std::vector<GraspAttempt> attempts;
  double plan_ms_mean = 0.0;    // planning step time
  double plan_ms_max = 0.0;
  double wall_s = 0.0;          // whole episode incl. rendering and physics
  std::string config_json;      // the full configuration the episode ran with, and the commit
  [[nodiscard]] int graspAttempts() const { return static_cast<int>(attempts.size()); }
  // Of the last attempted grasp; 0 without an attempt.
  [[nodiscard]] double lastGraspQuality() const {
    return attempts.empty() ? 0.0 : attempts.back().quality;
  }
  bool operator==(const EpisodeResult&) const = default;
};

// Empty when the record can be stored: a valid spec, finite non-negative numbers, counts >= 0,
// attempts with finite qualities in [0, 1] and steps in [0, steps); otherwise what is wrong,
// naming the field.
[[nodiscard]] std::string validateEpisodeResult(const EpisodeResult& result);

}  // namespace apm::experiments
