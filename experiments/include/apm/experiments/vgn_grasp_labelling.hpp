#pragma once
// VGN's grasp sampling and labelling (generate_data.py: sample_grasp_point, evaluate_grasp_point)
// on our observed surface, judged by our Bullet judge.
//
// Per grasp: draw a point of the cropped surface cloud uniformly until its normal n (pointing to
// free space) has z > min_normal_z; draw d uniform in [-eps, 1 + eps] * finger depth; the VGN
// frame's origin is point + d n (the fingers then reach finger depth - d past the surface); a
// draw whose origin lies outside the workspace less crop_margin_m per side is drawn again (VGN
// keeps such grasps and drops them afterwards, in its data notebook: the same distribution
// without judging what is thrown away). The frame's z axis is -n, its x axis the world x made
// orthogonal to z (world y if x is parallel to z), then it is rotated by each yaw of
// linspace(0, pi, yaws_per_point) about z. Each yaw is one trial of the
// judge's physical criterion (approach clear, fingers closed, object carried through the lift) on
// the object nearest the drawn point; the gripper opens fully. Label 1 if any yaw succeeded; the
// stored yaw is the middle of the longest run of successes (VGN's widest peak) with the opening
// measured there; a failure keeps the last yaw (pi) and the maximum opening, as VGN's loop does.
#include <cstdint>
#include <vector>

#include "apm/core/point_cloud.hpp"
#include "apm/core/random.hpp"
#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_grasp_sample.hpp"
#include "apm/experiments/vgn_workspace_scene.hpp"

namespace apm::experiments {

// The middle (rounded down) of the longest run of successes, the first such run on ties; -1 when
// none succeeded. (VGN: scipy.signal.find_peaks over [0, s..., 0], argmax of the peak widths.)
[[nodiscard]] int widestSuccessRunMiddle(const std::vector<std::uint8_t>& successes);

// The surface points VGN samples from: within crop_margin_m of the workspace's sides and from
// crop_above_plane_m above the table top (cloud in the world frame).
[[nodiscard]] core::PointCloud cropVgnCloud(const VgnDataConfig& config,
                                            const VgnWorkspaceScene& ws,
                                            const core::PointCloud& cloud_W);

// The scene object whose surface lies nearest p_W (the first on ties; 0 when none lies within
// 0.1 m): the object whose lift a trial checks.
[[nodiscard]] int nearestVgnObject(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                                   const Eigen::Vector3d& p_W,
                                   const sim::ObjectCatalog& catalog = sim::ycbCatalog());

// Judges one stored grasp against the scene (its target_object's lift); true on success.
[[nodiscard]] bool judgeVgnGrasp(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                                 const VgnGraspSample& grasp,
                                 const sim::ObjectCatalog& catalog = sim::ycbCatalog());

// grasps_per_scene grasps from the cropped cloud (none for a scene without objects; fewer only if
// no draw passes the normal and position tests within max_point_draws draws). The cloud needs
// normals (std::invalid_argument otherwise).
[[nodiscard]] std::vector<VgnGraspSample> sampleVgnGrasps(
    const VgnDataConfig& config, const VgnWorkspaceScene& ws, const core::PointCloud& cropped_W,
    core::Rng& rng, const sim::ObjectCatalog& catalog = sim::ycbCatalog());

}  // namespace apm::experiments
