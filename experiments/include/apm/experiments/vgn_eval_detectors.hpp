#pragma once
// The detectors an evaluation compares, as it configures them: the whole workspace is the target
// box, so the geometric detector does not restrict contacts to a target (target_contacts_only
// off); both threshold at the evaluation's q_th and use the judge's gripper. The learnt one runs
// its network on one thread (the evaluation parallelises over scenes).
#include <memory>
#include <string>
#include <vector>

#include "apm/core/grasp_detector.hpp"
#include "apm/core/vgn_network.hpp"
#include "apm/experiments/vgn_eval_config.hpp"

namespace apm::experiments {

struct VgnEvalDetectorEntry {
  VgnEvalDetector kind = VgnEvalDetector::Geometric;
  std::shared_ptr<const core::GraspDetector> detector;  // const detect(): shared by the threads
};

// In config.detectors order. weights is used only for Vgn (std::invalid_argument when it is
// needed and null, or a detector config fails its validation).
[[nodiscard]] std::vector<VgnEvalDetectorEntry> makeVgnEvalDetectors(
    const VgnEvalConfig& config, const std::shared_ptr<const core::VgnWeights>& weights);

}  // namespace apm::experiments
