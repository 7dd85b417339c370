#pragma once
// The grasp-detector port (VGN's contract): from the target TSDF, grasps with quality and width,
// after smoothing, masking, thresholding at q_th and non-maximum suppression, filtered to the
// target box. Implementations: the geometric antipodal detector in core/; a learnt VGN could be
// another.
#include <vector>

#include "apm/core/aabb.hpp"
#include "apm/core/grasp.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

class GraspDetector {
 public:
  virtual ~GraspDetector() = default;
  // Grasps on the target: inside target_box_W by the detector's filter point (grasp_admissibility.hpp),
  // best first.
  [[nodiscard]] virtual std::vector<Grasp> detect(const TsdfVolume& tsdf,
                                                  const Aabb& target_box_W) const = 0;
};

}  // namespace apm::core
