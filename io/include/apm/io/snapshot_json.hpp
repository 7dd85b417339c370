#pragma once
// A planning step's snapshot as JSON: what the episode log, the WebSocket stream and the UI read.
// Poses are {"position_m": [x, y, z], "orientation_wxyz": [w, x, y, z]}; base poses
// {"x_m", "y_m", "yaw_rad"}. Write-only: snapshots flow out of the planner, never back in.
#include <nlohmann/json.hpp>

#include "apm/core/step_snapshot.hpp"

namespace apm::io {

[[nodiscard]] nlohmann::json toJson(const core::Pose2& pose);
[[nodiscard]] nlohmann::json poseToJson(const Eigen::Isometry3d& T);
[[nodiscard]] nlohmann::json toJson(const core::Decision& decision);
[[nodiscard]] nlohmann::json toJson(const core::StepSnapshot& snapshot);

}  // namespace apm::io
