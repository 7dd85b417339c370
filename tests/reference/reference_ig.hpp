#pragma once
// The rear-side IG of one view, transcribed literally from the sampling rule documented in
// apm/core/information_gain.hpp (rules 1-5): every pixel of the pattern, every sample of every
// ray from t_min, the TsdfVolume's own accessors, a std::set for uniqueness. No precomputation,
// no clipping, no early outs beyond the rule's own cut. Double precision throughout. It exists to
// check the fast implementation count for count and to time it against.
#include <cstdint>

#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/camera.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::reference {

[[nodiscard]] std::int64_t referenceRearSideIg(const core::TsdfVolume& volume,
                                               const core::Aabb& target_box_W,
                                               const Eigen::Isometry3d& T_W_C,
                                               const core::CameraIntrinsics& intrinsics,
                                               const core::InformationGainConfig& config = {});

}  // namespace apm::reference
