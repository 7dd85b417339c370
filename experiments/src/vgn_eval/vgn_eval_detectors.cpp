#include "apm/experiments/vgn_eval_detectors.hpp"

#include <algorithm>
#include <stdexcept>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/vgn_grasp_detector.hpp"

namespace apm::experiments {

namespace {

std::shared_ptr<const core::GraspDetector> geometric(const VgnEvalConfig& config) {
  core::AntipodalGraspDetectorConfig c;
  c.gripper = config.data.gripper;
  c.quality_threshold = config.quality_threshold;
  c.target_contacts_only = false;  // no target: every object in the workspace may be grasped
  return std::make_shared<core::AntipodalGraspDetector>(c);
}

std::shared_ptr<const core::GraspDetector> learnt(
    const VgnEvalConfig& config, const std::shared_ptr<const core::VgnWeights>& weights) {
  if (!weights) throw std::invalid_argument("makeVgnEvalDetectors: vgn needs weights");
  core::VgnNetworkConfig net;
  net.num_threads = 1;  // the evaluation runs scenes in parallel instead
  core::VgnGraspDetectorConfig c;
  c.gripper = config.data.gripper;
  c.postprocess.quality_threshold = config.quality_threshold;
  return std::make_shared<core::VgnGraspDetector>(
      std::make_shared<const core::VgnNetwork>(*weights, net), c);
}

}  // namespace

std::vector<VgnEvalDetectorEntry> makeVgnEvalDetectors(
    const VgnEvalConfig& config, const std::shared_ptr<const core::VgnWeights>& weights) {
  std::vector<VgnEvalDetectorEntry> out;
  for (const VgnEvalDetector kind : config.detectors)
    out.push_back({kind, kind == VgnEvalDetector::Vgn ? learnt(config, weights) : geometric(config)});
  return out;
}

}  // namespace apm::experiments
