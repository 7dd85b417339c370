#pragma once
// The learnt grasp detector: VGN's network and post-processing (vgn_network.hpp,
// vgn_postprocess.hpp) behind the GraspDetector port, the geometric detector's alternative.
//
// detect(): the TSDF in VGN's grid convention (vgn_grid.hpp; the volume must be 40^3), one
// forward pass, VGN's process() and select() at the config's q_th, then each voxel grasp in our
// frames: VGN's frame sits at the base of the fingers at origin_W + index * voxel with the
// predicted rotation (z = approach, y = closing); our core::Grasp frame has the same axes and its
// origin at the contacts, (finger_depth_m - fingertip_past_centre_m) further along z
// (vgnFingerBaseToGrasp). Width = predicted width (voxels) x voxel, clamped to the gripper's
// maxWidth_m(). The geometric detector's admissibility filters (grasp_admissibility.hpp): with
// filter_points = Reference, as the reference filters VGN's frame, the finger base (VGN's origin)
// more than min_height_above_origin_m above the TSDF origin and the fingertip point (VGN's origin
// + finger_depth_m z) inside the target box; with ContactCentre our grasp centre for both; no
// approach from below, top grasps dropped when reject_top_grasps. By default they zero
// inadmissible voxels before the non-maximum suppression, as the geometric detector filters its
// candidates before its volume: VGN predicts one grasp per voxel, mostly from above on a pile, so with top grasps rejected (as
// ActPerMoMa does) a top grasp would otherwise suppress the side grasps next to it.
// filter_before_selection = false filters select()'s output, as the reference filters VGN's.
// Output: quality descending, then voxel index; deterministic for a given network config (thread
// count and kernel).
#include <memory>
#include <string>
#include <vector>

#include "apm/core/grasp_admissibility.hpp"
#include "apm/core/grasp_detector.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/vgn_network.hpp"
#include "apm/core/vgn_postprocess.hpp"

namespace apm::core {

struct VgnGraspDetectorConfig {
  GripperModel gripper;  // frame offset and the width clamp; VGN's (Panda-sized) gripper
  // VGN's post-processing; quality_threshold is q_th (the policy's, paper's best 0.8).
  VgnPostprocessConfig postprocess{.quality_threshold = 0.8};
  // Filters, as the geometric detector's (antipodal_grasp_detector.hpp).
  double min_height_above_origin_m = 0.03;
  double max_approach_up_z = 0.0;
  bool reject_top_grasps = false;
  double top_grasp_min_down_z = 0.7071;
  // The points the box and height filters test; Reference: the finger base and the fingertip.
  GraspFilterPoints filter_points = GraspFilterPoints::Reference;
  bool table_check = false;          // the open gripper above the table top + clearance
  double table_clearance_m = 0.002;
  bool filter_before_selection = true;  // filters before NMS (else after it, as the reference)

  [[nodiscard]] std::string validate() const;  // empty when usable, else the field named
  bool operator==(const VgnGraspDetectorConfig&) const = default;
};

// T_G_vgn's inverse offset: our grasp frame from VGN's finger-base frame (same axes, moved along z).
[[nodiscard]] Eigen::Isometry3d vgnFingerBaseToGrasp(const Eigen::Isometry3d& T_W_vgn,
                                                     const GripperModel& gripper);

class VgnGraspDetector final : public GraspDetector {
 public:
  using Config = VgnGraspDetectorConfig;

  // What one detection went through (tests, benchmarks, visualisation).
  struct Detail {
    std::vector<float> grid;             // the network's input, 40^3
    std::vector<float> quality;          // after process() (and the filters), before NMS
    std::vector<VgnVoxelGrasp> selected; // select()'s output, before our filters
  };

  // Throws std::invalid_argument for a null network or a config that fails validate().
  VgnGraspDetector(std::shared_ptr<const VgnNetwork> network, const Config& config = Config{});

  // Throws std::invalid_argument unless the volume is 40^3 (the network's grid).
  [[nodiscard]] std::vector<Grasp> detect(const TsdfVolume& tsdf,
                                          const Aabb& target_box_W) const override;
  [[nodiscard]] std::vector<Grasp> detect(const TsdfVolume& tsdf, const Aabb& target_box_W,
                                          Detail* detail) const;

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const VgnNetwork& network() const { return *network_; }

 private:
  std::shared_ptr<const VgnNetwork> network_;
  Config config_;
};

}  // namespace apm::core
