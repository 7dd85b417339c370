#pragma once
// The default grasp detector: geometric antipodal grasps from the TSDF, behind VGN's contract
// (grasp_detector.hpp). Section II-C of the paper with VGN's post-processing.
//
// 1. Contacts: every zero crossing between two observed voxels (a voxel edge with a sign change)
//    near the target box, with the outward normal n = normalised TSDF gradient (central
//    differences over observed voxels, Sobel-averaged over the 3 x 3 perpendicular neighbours).
// 2. Pairs: from a contact p1, march inwards along -n1 (half-voxel steps, the crossing bisected;
//    unobserved voxels read -1, i.e. as inside) to where the TSDF turns positive again: p2. The
//    closing axis y is then the bisector of both inward normals and both contacts are found
//    again along it from their midpoint (twice), which cancels the symmetric normal tilt a
//    projective TSDF has near edges and rims. Kept if min_width_m <= width = |p2 - p1| <=
//    gripper.maxWidth_m() and both normals lie in the friction cone (angle to y <= atan(mu)).
//    Grasp centre c = (p1 + p2) / 2 (the origin of G; fingertips t past it, gripper_model.hpp).
// 3. Orientations: approach_count approach directions z perpendicular to y (the first the one
//    closest to straight down), those failing the filters (below) dropped, the rest tried
//    most horizontal first; each must keep the gripper body (finger and palm box hulls sampled
//    at body_sample_spacing_vox) out of occupied voxels (nearest voxel observed with tsdf < 0,
//    confirmed by the trilinear observed TSDF < 0) and out of unobserved voxels: unseen space
//    may hold the back of the object or a neighbour, so a body sample there is a collision
//    (the reference's VGN was trained so); outside the grid counts as free.
// 4. Quality in [0, 1] = antipodality * support(p1) * support(p2):
//    antipodality = prod over both contacts of 1 - (angle / atan(mu))^2;
//    support = share of a 3 x 3 patch around the contact (in its tangent plane, spacing
//      support_spacing_vox) where the surface is observed (observed inside and outside, sign
//      change); an unobserved patch point earns unobserved_surface_credit instead of 1.
//    A clean antipodal grasp on a fully observed face scores about 0.95-1.0 before smoothing.
// 5. Quality volume ("for every voxel a grasp"): a voxel holds the best grasp whose centre lies
//    within label_radius_vox (Chebyshev) of it (a grasp tolerates a centre 1-2 voxels off, and
//    VGN's output is smooth at that scale; a one-voxel-thin sheet of centres would lose 60% of
//    its quality to the smoothing); then, as VGN: Gaussian smoothing (sigma in voxels),
//    masking to voxels within mask_distance_m of an observed surface voxel, threshold q_th,
//    max-filter non-maximum suppression; a grasp keeps its exact pose, the smoothed quality and
//    the voxel it was selected at (the stability tracker's key). One grasp per pair and sector.
//    Sectors: VGN keeps one grasp per voxel, so a box's grasps across its two narrow sides (whose
//    centres share the box's axis) and all approach directions but one would compete for the
//    same voxels; the planner needs approach variety (reachability from goals all around), so
//    there is one volume per approach_sectors azimuth sector of the approach direction (plus
//    one for approaches steeper than 60 deg); approach_sectors = 1 is VGN's single volume.
// Target only (target_contacts_only): both contacts must lie on the target's observed surface
// (target_segmentation.hpp: the connected observed surface the rough box holds), so a grasp that
// would close on a neighbour reaching into the rough box is not offered.
// Filters (reference; grasp_admissibility.hpp, shared with the learnt detector): with
// filter_points = Reference the finger base (VGN's grasp origin, d - t behind the centre) lies
// more than min_height_above_origin_m above the TSDF origin and the fingertip point (t past the
// centre) inside the target box; with ContactCentre the centre does both. No approach from below
// (z_W.z > max_approach_up_z); top grasps (z_W.z < -top_grasp_min_down_z) rejected when
// reject_top_grasps (off: in the reference only ActPerMoMa drops top grasps, in its own step,
// and the baselines keep them; the paper's text does not say it). The points move with the
// approach, so the filters are applied per orientation in step 3 (an inadmissible orientation
// gives way to another of the same pair), to candidates before the volume, so an inadmissible
// grasp cannot suppress an admissible neighbour; pairs are prefiltered on their centre with the
// slack the Reference points allow (t outside the box, d - t below the height limit).
// The returned grasps are checked once more exactly: no occupied voxel centre inside the finger
// or palm boxes. Output: quality descending, then voxel index; deterministic.
// Speed: pairs are evaluated in descending order of their quality bound, and a pair that can no
// longer raise any voxel of the volume is skipped (exact: the output is the same). surface_stride
// > 1 keeps every n-th contact for larger grids.
#include <cstddef>
#include <string>
#include <vector>

#include "apm/core/grasp_admissibility.hpp"
#include "apm/core/grasp_detector.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/target_segmentation.hpp"

namespace apm::core {

struct AntipodalGraspDetectorConfig {
  GripperModel gripper;
  double friction_coefficient = 0.5;   // mu; friction cone half-angle atan(mu) = 26.6 deg
  double min_width_m = 0.01;           // VGN's minimum width (1.33 voxels of 7.5 mm)
  // Approach directions around the closing axis: 24 = 15 deg steps from straight down, so that
  // 45 deg is among them (with top grasps rejected, the only tilt that lifts the Reference finger
  // base above the limit on a low object such as a 36 mm banana); 12 (30 deg steps) skips it.
  int approach_count = 24;
  // Quality terms.
  double support_spacing_vox = 1.0;         // patch spacing around each contact
  double unobserved_surface_credit = 0.25;  // support earned by an unobserved patch point
  double body_sample_spacing_vox = 1.0;     // body collision samples at most this far apart
  // VGN post-processing (reference values).
  int approach_sectors = 8;         // quality volumes by approach azimuth (1 = VGN: one per voxel)
  int label_radius_vox = 2;         // a voxel's grasp: the best one centred within this distance
  double smoothing_sigma_vox = 1.0; // Gaussian smoothing of the quality volume
  double mask_distance_m = 0.04;    // keep voxels this close to an observed surface voxel
  double quality_threshold = 0.8;   // q_th (paper's best setting)
  int nms_size_vox = 3;             // max-filter size of the non-maximum suppression
  // Filters (reference): grasp centres more than 0.03 m above the TSDF origin (which sits 0.01 m
  // above the table), for upright objects on the table.
  double min_height_above_origin_m = 0.03;
  double max_approach_up_z = 0.0;       // approach z_W.z above this = from below
  bool reject_top_grasps = false;       // the policy's choice (top_grasp_filter)
  double top_grasp_min_down_z = 0.7071; // a top grasp: z_W.z < -this (45 deg below horizontal)
  // Which gripper points the box and height filters test (grasp_admissibility.hpp): Reference
  // (the authors': finger base for the height, fingertip for the box) or ContactCentre.
  GraspFilterPoints filter_points = GraspFilterPoints::Reference;
  // Ours: drop grasps whose open gripper reaches below the table top + table_clearance_m (the
  // TSDF starts 1 cm above the table, so the collision test does not see it); off: the reference.
  bool table_check = false;
  double table_clearance_m = 0.002;
  int surface_stride = 1;               // use every n-th contact (1 = all)
  bool target_contacts_only = true;     // both contacts on the target's observed surface
  TargetSegmentationConfig target_segmentation;

  [[nodiscard]] std::string validate() const;  // empty when usable, else the offending field
  bool operator==(const AntipodalGraspDetectorConfig&) const = default;
};

class AntipodalGraspDetector final : public GraspDetector {
 public:
  using Config = AntipodalGraspDetectorConfig;

  // What one detection went through (tests, benchmarks, visualisation).
  struct Detail {
    std::vector<float> raw_quality;  // before smoothing, TsdfVolume::index layout
    std::vector<float> quality;      // smoothed and masked, before threshold and NMS
    std::size_t contacts = 0;        // surface points considered
    std::size_t pairs = 0;           // antipodal pairs passing width, friction, centre prefilter
    std::size_t pairs_evaluated = 0; // pairs whose orientations were collision-checked
    std::size_t candidates = 0;      // pairs with a collision-free orientation
    std::size_t rejected_exact = 0;  // selected grasps dropped by the exact penetration check
  };

  // Throws std::invalid_argument if config.validate() fails.
  explicit AntipodalGraspDetector(const Config& config = Config{});

  [[nodiscard]] std::vector<Grasp> detect(const TsdfVolume& tsdf,
                                          const Aabb& target_box_W) const override;
  [[nodiscard]] std::vector<Grasp> detect(const TsdfVolume& tsdf, const Aabb& target_box_W,
                                          Detail* detail) const;

  [[nodiscard]] const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace apm::core
