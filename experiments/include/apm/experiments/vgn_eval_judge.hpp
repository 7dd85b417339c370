#pragma once
// One evaluation scene through the detectors: for each view count v, the 40^3 TSDF of the first
// v views (observeVgnScene, the generator's observation), each detector with the whole workspace
// as its target box, and its top grasp executed by our judge on the settled scene under both
// criteria (sim::judgeGraspBothCriteria: the physical one, and the reference's teleported arm);
// the object whose lift counts is the one nearest the grasp's centre (as the generator labels
// its grasps).
#include <vector>

#include "apm/core/grasp.hpp"
#include "apm/experiments/vgn_eval_config.hpp"
#include "apm/experiments/vgn_eval_detectors.hpp"
#include "apm/experiments/vgn_eval_record.hpp"
#include "apm/experiments/vgn_eval_scene.hpp"
#include "apm/sim/depth_renderer.hpp"

namespace apm::experiments {

// The workspace cube in the world: every detector's target box.
[[nodiscard]] core::Aabb vgnWorkspaceBox(const VgnDataConfig& config, const VgnWorkspaceScene& ws);

// Judges one grasp on the scene as the evaluation does: fills target_object, outcome,
// judge_detail, reference_success and reference_detail of `record` (outcome NoGrasp, no
// reference success and target -1 when record.top is empty).
void judgeVgnEvalGrasp(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                       VgnEvalRecord& record);

// The records of one scene: config.view_counts order, then config.detectors order. The renderer's
// camera must be config.data.camera (std::invalid_argument otherwise).
[[nodiscard]] std::vector<VgnEvalRecord> evaluateVgnEvalScene(
    const VgnEvalConfig& config, const std::vector<VgnEvalDetectorEntry>& detectors,
    const VgnEvalScene& scene, sim::DepthRenderer& renderer);

}  // namespace apm::experiments
