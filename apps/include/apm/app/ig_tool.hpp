#pragma once
// actpermoma-ig: the rear-side IG (core/information_gain.hpp) of camera views over a saved grid.
//
// Request (JSON file):
//   {"grid": "tsdf.npy",                      .npy + .json sidecar (io/tsdf_io.hpp); a relative
//                                             path is relative to the request file's folder
//    "target_box": {"min_m": [x, y, z], "max_m": [x, y, z]},   the rough target box, world
//    "intrinsics": {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px"},  optional,
//                                             default: the reference head camera (320x240)
//    "config": {"pixel_step_px", "pixel_step_range_m", "ray_start_before_box_m",
//               "ray_end_after_box_m", "march_step_voxels", "box_margin_m": [x, y, z],
//               "observed_band_limit", "num_threads"},       optional, InformationGainConfig
//    "views": [ {"position_m": [x, y, z], "quaternion_wxyz": [w, x, y, z]}   camera -> world
//             | {"T_W_C": [[r00, r01, r02, tx], [..], [..], [0, 0, 0, 1]]}  rows, rigid
//             , ... ]}
// Poses are T_W_C of the optical frame (z forward, x right, y down). Quaternions are normalised
// (norm must lie in [0.5, 2]); matrices must be rigid within 1e-6. Unknown fields are errors.
//
// Output (stdout): {"grid": path, "countable_voxels": n, "ig": [per view, in order],
//                   "views": [{"index": i, "ig": n}, ...], "config": {...}, "intrinsics": {...}}
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/information_gain.hpp"

namespace apm::app {

struct IgToolRequest {
  std::string grid_path;  // resolved
  core::Aabb target_box_W;
  core::CameraIntrinsics intrinsics;
  core::InformationGainConfig config;
  std::vector<Eigen::Isometry3d> T_W_C;
};

// base_dir resolves a relative grid path. Throws std::runtime_error naming the offending field.
[[nodiscard]] IgToolRequest parseIgRequest(const nlohmann::json& j, const std::string& base_dir = ".");
[[nodiscard]] nlohmann::json toJson(const core::InformationGainConfig& c);
void fromJson(const nlohmann::json& j, core::InformationGainConfig& out);

// Loads the grid and scores the views (std::runtime_error for a bad grid).
[[nodiscard]] nlohmann::json runIgRequest(const IgToolRequest& request);

// The whole tool: args without argv[0]. Writes the JSON to out, messages to err; returns the
// exit code (0 ok, 1 bad input or files, 2 usage). Never throws.
int igToolMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace apm::app
