#pragma once
// One scene of VGN's training data (Breyer et al. 2020, ethz-asl/vgn scripts/generate_data.py),
// made in our simulator. The protocol as implemented (numbers: vgn_data_config.hpp):
//  1. Scene: a 0.6 m square table whose top is the plane, the 0.3 m workspace cube on it with the
//     top at z = 0.05 in the cube's frame; Poisson(4) + 1 models from our YCB catalogue (with
//     replacement), as a pile (dropped into a bin, bin removed) or packed (upright, random yaw,
//     touching nothing); settled in Bullet, objects whose origin left the cube removed
//     (vgn_workspace_scene.hpp). Our objects keep their size (VGN scales its meshes by 0.7-1.0).
//  2. Views: 1-6 depth images (640x480, f = 540, clean depth up to 2 m) from random cameras on a
//     sphere of radius 0.48-0.72 m around the cube's bottom centre, polar angle up to 45 degrees,
//     integrated into the 40^3 grid and a 120^3 TSDF (vgn_observation.hpp).
//  3. Cloud: the 120^3 TSDF's surface points with normals, cropped 2 cm inside the cube's sides
//     and from 5 mm above the top. Empty (or no object left): the scene is drawn again (VGN
//     skips it); after max_scene_attempts such draws it is stored with no grasps.
//  4. Grasps: grasps_per_scene points of the cloud, each tried at 6 yaws and labelled by our
//     Bullet judge's physical criterion (vgn_grasp_labelling.hpp). VGN counts any object coming
//     along; ours checks the object nearest the drawn point. VGN's side grasps retreat upwards
//     and top grasps back along the approach; our judge lifts 5 cm straight up for all.
//  5. Stored: the grid in VGN's convention (vgn_grid.hpp) and every grasp, positives and
//     negatives alike (VGN balances them when it builds its data set; the trainer does that).
// Everything scene k draws comes from one Rng seeded with vgnSceneSeed(run seed, k), so its
// content depends on (seed, k) alone, whatever the thread count or the order scenes run in.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_grasp_sample.hpp"
#include "apm/experiments/vgn_workspace_scene.hpp"
#include "apm/sim/depth_renderer.hpp"

namespace apm::experiments {

[[nodiscard]] std::uint64_t vgnSceneSeed(std::uint64_t run_seed, std::uint64_t scene_index);

struct VgnSceneData {
  std::uint64_t scene_index = 0;
  std::uint64_t scene_seed = 0;
  VgnSceneKind kind = VgnSceneKind::Pile;
  int attempts = 0;                         // draws until the cloud was not empty
  VgnWorkspaceScene workspace;              // the scene of the last draw
  std::vector<Eigen::Isometry3d> views_T_W_C;
  std::vector<float> grid;                  // (1, r, r, r), VGN's convention
  std::size_t cloud_points = 0;             // after cropping
  std::vector<VgnGraspSample> grasps;
  [[nodiscard]] int positives() const;
};

// The renderer's camera must be config.camera. Throws std::invalid_argument for a bad config.
VgnSceneData generateVgnScene(const VgnDataConfig& config, VgnSceneKind kind,
                              std::uint64_t run_seed, std::uint64_t scene_index,
                              sim::DepthRenderer& renderer,
                              const sim::ObjectCatalog& catalog = sim::ycbCatalog());

}  // namespace apm::experiments
