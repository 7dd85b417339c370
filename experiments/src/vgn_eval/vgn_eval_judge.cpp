#include "apm/experiments/vgn_eval_judge.hpp"

#include <chrono>
#include <stdexcept>

#include "apm/experiments/vgn_grasp_labelling.hpp"
#include "apm/experiments/vgn_observation.hpp"
#include "apm/sim/grasp_judge.hpp"

namespace apm::experiments {

core::Aabb vgnWorkspaceBox(const VgnDataConfig& config, const VgnWorkspaceScene& ws) {
  return {ws.origin_W, ws.origin_W + Eigen::Vector3d::Constant(config.workspace_size_m)};
}

namespace {

VgnEvalOutcome outcomeOf(sim::GraspJudgement judgement) {
  switch (judgement) {
    case sim::GraspJudgement::Success: return VgnEvalOutcome::Success;
    case sim::GraspJudgement::Slipped: return VgnEvalOutcome::Slipped;
    case sim::GraspJudgement::Collided: return VgnEvalOutcome::Collided;
    case sim::GraspJudgement::Missed: return VgnEvalOutcome::Missed;
  }
  return VgnEvalOutcome::Missed;
}

}  // namespace

void judgeVgnEvalGrasp(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                       VgnEvalRecord& record) {
  record.target_object = -1;
  record.outcome = VgnEvalOutcome::NoGrasp;
  record.judge_detail.clear();
  record.reference_success = false;
  record.reference_detail.clear();
  if (!record.top || ws.scene.objects.empty()) return;
  sim::Scene scene = ws.scene;
  record.target_object = nearestVgnObject(config, ws, record.top->T_W_G.translation());
  scene.target_index = record.target_object;
  const sim::GraspJudgements r = sim::judgeGraspBothCriteria(
      scene, record.top->T_W_G, record.top->width_m, config.gripper, config.judge);
  record.outcome = outcomeOf(r.physical.judgement);
  record.judge_detail = r.physical.detail;
  record.reference_success = r.reference.judgement == sim::GraspJudgement::Success;
  record.reference_detail = r.reference.detail;
}

namespace {

VgnEvalRecord detectAndJudge(const VgnEvalConfig& config, const VgnEvalDetectorEntry& entry,
                             const VgnEvalScene& scene, const core::TsdfVolume& tsdf, int views) {
  VgnEvalRecord r;
  r.scene_index = scene.index;
  r.scene_seed = scene.seed;
  r.kind = scene.kind;
  r.objects = static_cast<int>(scene.workspace.scene.objects.size());
  r.views = views;
  r.detector = entry.kind;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<core::Grasp> grasps =
      entry.detector->detect(tsdf, vgnWorkspaceBox(config.data, scene.workspace));
  r.detection_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.grasps = grasps.size();
  if (!grasps.empty()) r.top = grasps.front();
  judgeVgnEvalGrasp(config.data, scene.workspace, r);
  return r;
}

}  // namespace

std::vector<VgnEvalRecord> evaluateVgnEvalScene(const VgnEvalConfig& config,
                                                const std::vector<VgnEvalDetectorEntry>& detectors,
                                                const VgnEvalScene& scene,
                                                sim::DepthRenderer& renderer) {
  std::vector<VgnEvalRecord> out;
  for (const int views : config.view_counts) {
    if (views < 1 || static_cast<std::size_t>(views) > scene.views_T_W_C.size())
      throw std::invalid_argument("evaluateVgnEvalScene: the scene has " +
                                  std::to_string(scene.views_T_W_C.size()) + " views, not " +
                                  std::to_string(views));
    const std::vector<Eigen::Isometry3d> first(scene.views_T_W_C.begin(),
                                               scene.views_T_W_C.begin() + views);
    const VgnObservation obs = observeVgnScene(config.data, scene.workspace, first, renderer);
    for (const VgnEvalDetectorEntry& entry : detectors)
      out.push_back(detectAndJudge(config, entry, scene, obs.grid, views));
  }
  return out;
}

}  // namespace apm::experiments
