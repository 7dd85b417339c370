#pragma once
// How an episode is set up beyond its policy's hyperparameters: which grasps every policy may
// take (the grasp rule), how the baselines execute a grasp, whether ActPerMoMa checks
// executability inside its utility, the view budget, and how the learnt detector post-processes.
// Two presets fill them in per scene kind:
//  - reference: the authors' experiment as their code runs it (../shared/reference/
//    reference-setup.md): any approach in simple and complex scenes, side grasps only for every
//    policy in the hard cell (inferred from Table I's IG-only rows), baselines on the left arm at
//    the base's own yaw, no executability check, 40 views in the hard cell (inferred from the
//    paper's variances), VGN's post-processing as the branch the authors install;
//  - robot: what serves a real robot best: both arms ranked by the reachability map for every
//    policy, the executability check on, top grasps dropped inside the detector (before its
//    non-maximum suppression, so a top grasp cannot suppress the side grasps beside it).
// The hard cell is side grasps only and 40 views in both presets: that is what the scene kind
// means. A cell may override each setting (PolicyOverrides); the override is then its label's.
#include <cstdint>
#include <string>
#include <vector>

#include "apm/core/path_utility.hpp"
#include "apm/sim/scene.hpp"

namespace apm::experiments {

enum class GraspRule : std::uint8_t {
  Any,                 // every approach but from below
  SideOnly,            // every policy: no approach more than 45 deg below the horizontal
  ActPerMoMaSideOnly,  // the authors' release as shipped: ActPerMoMa side only, baselines any
};
// "any", "side_only", "actpermoma_side_only".
[[nodiscard]] const char* toString(GraspRule rule);
// Throws std::invalid_argument naming the string if unknown.
[[nodiscard]] GraspRule graspRuleFromString(const std::string& name);
[[nodiscard]] const std::vector<std::string>& graspRuleNames();  // in enum order

enum class BaselineArms : std::uint8_t {
  Reference,  // the authors' baselines: left arm, the base's own yaw first, no reachability map
  Ranked,     // both arms x 16 base yaws ordered by the reachability map (as ActPerMoMa)
  // A reading of the authors' IK as a local search: the left arm at the base's own yaw and the 5
  // yaws nearest it (+-67.5 deg at most), no map. Not the reference (their IK restarts from
  // random yaws): a sensitivity row for how far the baselines may turn before they grasp.
  LocalYaw,
};
// "reference", "ranked", "local_yaw".
[[nodiscard]] const char* toString(BaselineArms arms);
[[nodiscard]] BaselineArms baselineArmsFromString(const std::string& name);
[[nodiscard]] const std::vector<std::string>& baselineArmsNames();

// ActPerMoMa's executed grasp (core::GraspChoice): "best_reach" (the authors'),
// "best_quality_reachable".
[[nodiscard]] const char* toString(core::GraspChoice choice);
[[nodiscard]] core::GraspChoice graspChoiceFromString(const std::string& name);
[[nodiscard]] const std::vector<std::string>& graspChoiceNames();

enum class Preset : std::uint8_t { Reference, Robot };
// "reference", "robot".
[[nodiscard]] const char* toString(Preset preset);
[[nodiscard]] Preset presetFromString(const std::string& name);
[[nodiscard]] const std::vector<std::string>& presetNames();

// A top grasp approaches more than this below the horizontal (the authors' z_G . z_W < -cos).
inline constexpr double kTopGraspAngleFromDownRad = 0.7853981633974483;  // pi / 4

struct EpisodeSetup {
  GraspRule grasp_rule = GraspRule::Any;
  BaselineArms baseline_arms = BaselineArms::Reference;
  // ActPerMoMa's executability check and our arm activation (tau*'s own J_exec); off: the
  // authors' J_exec from the reachability map alone, the arm activated once any path reaches.
  bool exec_check = false;
  int max_views = 30;       // the view budget
  // Which reachable grasp ActPerMoMa executes: the authors' highest-R one, or the detector's
  // best-ranked one the map rates reachable.
  core::GraspChoice grasp_choice = core::GraspChoice::BestReach;
  // Every policy's detector drops grasps whose open gripper reaches below the table top (which
  // its TSDF does not see); off: the reference's filters only.
  bool table_check = false;
  // The rule's top grasps dropped inside the detector, before its non-maximum suppression
  // (false: after the detection, before the stability check, as the authors' ActPerMoMa).
  bool top_grasps_dropped_in_detector = false;
  // The learnt detector post-processes as VGN's devel branch (Gaussian sigma 1, size-3 local
  // maxima, no width filter, the filters after the selection); false: VGN's published defaults
  // with our filters before the selection.
  bool vgn_reference_postprocess = true;
  bool operator==(const EpisodeSetup&) const = default;
};

[[nodiscard]] EpisodeSetup presetSetup(Preset preset, sim::SceneKind kind);

// Whether policy `policy` drops top grasps under `rule`.
[[nodiscard]] bool dropsTopGrasps(GraspRule rule, const std::string& policy);
// The ActPerMoMa family (actpermoma, actpermoma_ig_only, actpermoma_no_weights).
[[nodiscard]] bool isActPerMoMaPolicy(const std::string& policy);

}  // namespace apm::experiments
