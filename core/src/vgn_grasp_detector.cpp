#include "apm/core/vgn_grasp_detector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "apm/core/vgn_grid.hpp"

namespace apm::core {
namespace {

// "a must ...; b must ...; " -> "prefix.a must ...; prefix.b must ...; "
std::string prefixed(const std::string& errors, const char* prefix) {
  std::string out;
  std::size_t begin = 0;
  while (begin < errors.size()) {
    std::size_t end = errors.find("; ", begin);
    end = end == std::string::npos ? errors.size() : end + 2;
    out.append(prefix).append(".").append(errors, begin, end - begin);
    begin = end;
  }
  return out;
}

// VGN's voxel grasp as our Grasp in the world frame.
Grasp toGrasp(const VgnVoxelGrasp& v, const TsdfVolume& tsdf, const GripperModel& gripper) {
  const double voxel_m = tsdf.voxelSize_m();
  Eigen::Isometry3d T_W_vgn = vgnGraspPose_G(v, voxel_m);
  T_W_vgn.translation() += tsdf.origin_W();  // the grid's axes are the world's
  Grasp g;
  g.T_W_G = vgnFingerBaseToGrasp(T_W_vgn, gripper);
  g.quality = static_cast<double>(v.quality);
  g.width_m = std::clamp(static_cast<double>(v.width_voxels) * voxel_m, 0.0, gripper.maxWidth_m());
  g.voxel = v.voxel;
  return g;
}

GraspFilters filtersOf(const VgnGraspDetectorConfig& c, const TsdfVolume& tsdf) {
  return {.gripper = c.gripper,
          .points = c.filter_points,
          .min_z_W = tsdf.origin_W().z() + c.min_height_above_origin_m,
          .max_approach_up_z = c.max_approach_up_z,
          .reject_top_grasps = c.reject_top_grasps,
          .top_grasp_min_down_z = c.top_grasp_min_down_z,
          .min_gripper_z_W = minGripperZ_W(c.table_check, tsdf.origin_W().z(), c.table_clearance_m)};
}

// Zeroes the voxels at or above q_th whose grasp is inadmissible (below it select() drops them).
void maskInadmissible(std::vector<float>& quality, const VgnOutput& out, const TsdfVolume& tsdf,
                      const Aabb& target_box_W, const VgnGraspDetectorConfig& c,
                      const GraspFilters& filters) {
  const auto threshold = static_cast<float>(c.postprocess.quality_threshold);
  for (int i = 0; i < kVgnResolution; ++i)
    for (int j = 0; j < kVgnResolution; ++j)
      for (int k = 0; k < kVgnResolution; ++k) {
        float& q = quality[tsdf.index(i, j, k)];
        if (q < threshold) continue;
        const Grasp g = toGrasp(vgnVoxelGraspAt(out, {i, j, k}, q), tsdf, c.gripper);
        if (!graspAdmissible(g.T_W_G, target_box_W, filters)) q = 0.0f;
      }
}

}  // namespace

std::string VgnGraspDetectorConfig::validate() const {
  std::ostringstream err;
  err << prefixed(gripper.validate(), "gripper") << prefixed(postprocess.validate(), "postprocess");
  if (!std::isfinite(min_height_above_origin_m)) err << "min_height_above_origin_m must be finite; ";
  if (!(table_clearance_m >= 0.0 && table_clearance_m < 0.1))
    err << "table_clearance_m must be in [0, 0.1); ";
  if (!(max_approach_up_z >= -1.0 && max_approach_up_z <= 1.0))
    err << "max_approach_up_z must be in [-1, 1]; ";
  if (!(top_grasp_min_down_z >= 0.0 && top_grasp_min_down_z <= 1.0))
    err << "top_grasp_min_down_z must be in [0, 1]; ";
  return err.str();
}

Eigen::Isometry3d vgnFingerBaseToGrasp(const Eigen::Isometry3d& T_W_vgn, const GripperModel& gripper) {
  const double base_to_contacts_m = gripper.finger_depth_m - gripper.fingertip_past_centre_m;
  return T_W_vgn * Eigen::Translation3d(0.0, 0.0, base_to_contacts_m);
}

VgnGraspDetector::VgnGraspDetector(std::shared_ptr<const VgnNetwork> network, const Config& config)
    : network_(std::move(network)), config_(config) {
  if (!network_) throw std::invalid_argument("VgnGraspDetector: network must not be null");
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("VgnGraspDetector::Config: " + err);
}

std::vector<Grasp> VgnGraspDetector::detect(const TsdfVolume& tsdf, const Aabb& target_box_W) const {
  return detect(tsdf, target_box_W, nullptr);
}

std::vector<Grasp> VgnGraspDetector::detect(const TsdfVolume& tsdf, const Aabb& target_box_W,
                                            Detail* detail) const {
  if (tsdf.resolution() != kVgnResolution) {
    std::string msg = "VgnGraspDetector::detect: tsdf resolution must be ";
    msg.append(std::to_string(kVgnResolution)).append(" (the network's grid), got ");
    throw std::invalid_argument(msg.append(std::to_string(tsdf.resolution())));
  }
  Detail local;
  Detail& d = detail ? *detail : local;
  d.grid = vgnGrid(tsdf);
  const VgnOutput out = network_->forward(d.grid);
  d.quality = vgnProcessQuality(d.grid, out, config_.postprocess);
  const GraspFilters filters = filtersOf(config_, tsdf);
  if (config_.filter_before_selection)
    maskInadmissible(d.quality, out, tsdf, target_box_W, config_, filters);
  d.selected = vgnSelectGrasps(d.quality, out, config_.postprocess);
  std::vector<Grasp> grasps;
  for (const VgnVoxelGrasp& v : d.selected) {
    const Grasp g = toGrasp(v, tsdf, config_.gripper);
    if (graspAdmissible(g.T_W_G, target_box_W, filters)) grasps.push_back(g);
  }
  std::stable_sort(grasps.begin(), grasps.end(), [&](const Grasp& a, const Grasp& b) {
    if (a.quality != b.quality) return a.quality > b.quality;
    return tsdf.index(a.voxel.x(), a.voxel.y(), a.voxel.z()) <
           tsdf.index(b.voxel.x(), b.voxel.y(), b.voxel.z());
  });
  return grasps;
}

}  // namespace apm::core
