#pragma once
// JSON (de)serialisation of the planner's configuration structs (core/), in the scheme of
// config_json.hpp, which includes this header (so fromJson<T>(j) there covers these too):
// toJson writes every field under its C++ name, units in the name as in core; fromJson starts
// from the in-class defaults, so a field left out keeps its default; an unknown field, a field of
// the wrong type, an unknown enum name or a struct that fails its validate() throws
// std::runtime_error naming the full path, e.g. "ActPerMoMaConfig.ig.march_step_voxels: ...".
// Nested structs are JSON objects under the member's name; a nested struct left out keeps the
// enclosing struct's default for it (ActPerMoMaConfig's ig uses PixelStepRule::PerView).
// Enums are lowercase names:
//   PixelStepRule         "fixed_range", "per_view"
//   GridHeuristic         "euclidean", "octile"
//   ViewSampling          "every_k_cells", "every_distance", "every_azimuth_step"
//   GraspStabilityConfig::Rule  "every_step", "window_mean"
//   GraspFilterPoints     "reference", "contact_centre"
// The fromJson overloads with `context` read a struct embedded in a larger document: errors name
// that path (e.g. fromJson(j["planner"], cfg, "experiment.planner")), and fields left out keep
// the value already in `out` (so fromJson(j, out) is the same on a default-constructed struct).
// `out` is only assigned when everything read and validated.
// Structs without a validate() in core (BaseMotionConfig, NaivePolicyConfig) get
// their nested members validated, not their own scalars.
#include <nlohmann/json.hpp>
#include <string>

#include "apm/core/actpermoma_policy.hpp"
#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/breyer_policy.hpp"
#include "apm/core/grasp_stability.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/momentum.hpp"
#include "apm/core/naive_policy.hpp"
#include "apm/core/navigation_map.hpp"
#include "apm/core/path_utility.hpp"
#include "apm/core/path_views.hpp"
#include "apm/core/perception.hpp"
#include "apm/core/policy_steps.hpp"
#include "apm/core/random_policy.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::io {

[[nodiscard]] nlohmann::json toJson(const core::InformationGainConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::GridAStarConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::MomentumConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::GraspStabilityConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::SupportPlaneConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::PerceptionConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::PathUtilityConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::GripperModel& c);
[[nodiscard]] nlohmann::json toJson(const core::TargetSegmentationConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::AntipodalGraspDetectorConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::BaseGoalConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::BaseMotionConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::PathViewConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::ExecCheckConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::ObservedWorldConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::ActPerMoMaConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::BreyerPolicyConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::NaivePolicyConfig& c);
[[nodiscard]] nlohmann::json toJson(const core::RandomPolicyConfig& c);

// Errors name the struct ("GridAStarConfig.heuristic: ...").
void fromJson(const nlohmann::json& j, core::InformationGainConfig& out);
void fromJson(const nlohmann::json& j, core::GridAStarConfig& out);
void fromJson(const nlohmann::json& j, core::MomentumConfig& out);
void fromJson(const nlohmann::json& j, core::GraspStabilityConfig& out);
void fromJson(const nlohmann::json& j, core::PerceptionConfig& out);
void fromJson(const nlohmann::json& j, core::PathUtilityConfig& out);
void fromJson(const nlohmann::json& j, core::GripperModel& out);
void fromJson(const nlohmann::json& j, core::AntipodalGraspDetectorConfig& out);
void fromJson(const nlohmann::json& j, core::BaseGoalConfig& out);
void fromJson(const nlohmann::json& j, core::BaseMotionConfig& out);
void fromJson(const nlohmann::json& j, core::PathViewConfig& out);
void fromJson(const nlohmann::json& j, core::ActPerMoMaConfig& out);
void fromJson(const nlohmann::json& j, core::BreyerPolicyConfig& out);
void fromJson(const nlohmann::json& j, core::NaivePolicyConfig& out);
void fromJson(const nlohmann::json& j, core::RandomPolicyConfig& out);

// Errors name `context`; fields left out keep `out`'s values. TsdfVolume::Config and
// NavigationMap::Config are here too because PerceptionConfig nests them (their two-argument forms
// are in config_json.hpp).
void fromJson(const nlohmann::json& j, core::TsdfVolumeConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::NavigationMapConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::InformationGainConfig& out,
              const std::string& context);
void fromJson(const nlohmann::json& j, core::GridAStarConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::MomentumConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::GraspStabilityConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::PerceptionConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::PathUtilityConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::GripperModel& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::AntipodalGraspDetectorConfig& out,
              const std::string& context);
void fromJson(const nlohmann::json& j, core::BaseGoalConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::BaseMotionConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::PathViewConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::ActPerMoMaConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::BreyerPolicyConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::NaivePolicyConfig& out, const std::string& context);
void fromJson(const nlohmann::json& j, core::RandomPolicyConfig& out, const std::string& context);

}  // namespace apm::io
