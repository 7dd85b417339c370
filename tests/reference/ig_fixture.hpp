#pragma once
// The fixed frame the rear-side IG is checked and timed on: the complex scene of seed 1, three
// rendered head-camera views (2 m from the rough target, 1.2 m high, at the start bearing and
// +-25 deg) integrated into the target TSDF; and the view sets scored on it.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/random.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::reference {

struct IgFixture {
  core::TsdfVolume volume;
  core::Aabb rough;
  core::CameraIntrinsics intrinsics;  // reference head camera, 320x240
  std::vector<Eigen::Isometry3d> views;  // the reference's 36 candidates
  std::string error;                      // non-empty if the frame could not be made
};

[[nodiscard]] IgFixture makeIgFixture();

// The reference's candidates: a sphere of radius 0.5 * box height + 1.9 m, 18 azimuths x camera
// heights 1.08 m and 1.42 m, looking at the box centre.
[[nodiscard]] std::vector<Eigen::Isometry3d> candidateViews(const core::Aabb& box);
// `count` views from up to 2.5 m around the box, looking near its centre.
[[nodiscard]] std::vector<Eigen::Isometry3d> randomViewsAround(const core::Aabb& box, int count,
                                                               core::Rng& rng);
// `count` views from inside or next to the 0.3 m grid: for many of them blocks of the grid lie
// behind the camera, the fast path's hardest case.
[[nodiscard]] std::vector<Eigen::Isometry3d> viewsNearTheGrid(const core::Aabb& box, int count,
                                                              core::Rng& rng);

}  // namespace apm::reference
