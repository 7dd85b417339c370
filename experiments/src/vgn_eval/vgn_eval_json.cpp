#include "apm/experiments/vgn_eval_json.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "apm/experiments/build_commit.hpp"
#include "apm/experiments/vgn_data_config_json.hpp"
#include "apm/experiments/vgn_shard.hpp"

namespace apm::experiments {

namespace {

constexpr const char* kFormat = "actpermoma-vgn-eval/2";  // 2: the reference criterion

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json graspJson(const core::Grasp& g) {
  const Eigen::Quaterniond q(g.T_W_G.rotation());
  return {{"position_W", vec(g.T_W_G.translation())},
          {"quat_wxyz_W", {q.w(), q.x(), q.y(), q.z()}},
          {"quality", g.quality},
          {"width_m", g.width_m},
          {"voxel", {g.voxel.x(), g.voxel.y(), g.voxel.z()}}};
}

// NaN (no cases) as null.
nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

nlohmann::json configJson(const VgnEvalConfig& c, const VgnEvalRun& run) {
  nlohmann::json detectors = nlohmann::json::array();
  for (const VgnEvalDetector d : c.detectors) detectors.push_back(vgnEvalDetectorName(d));
  return {{"scenes", c.scenes},
          {"seed", c.seed},
          {"kind", vgnKindChoiceName(c.kind)},
          {"threads", c.threads},
          {"quality_threshold", c.quality_threshold},
          {"view_counts", c.view_counts},
          {"detectors", detectors},
          {"geometric", {{"target_contacts_only", false}, {"target_box", "workspace"}}},
          {"vgn", {{"network_threads", 1}, {"target_box", "workspace"}}},
          {"weights", {{"path", c.weights_path}, {"sha256", run.weights_sha256}}},
          {"data", toJson(c.data)}};
}

}  // namespace

nlohmann::json toJson(const VgnEvalRecord& r) {
  return {{"scene", r.scene_index},
          {"scene_seed", r.scene_seed},
          {"kind", vgnSceneKindName(r.kind)},
          {"objects", r.objects},
          {"views", r.views},
          {"detector", vgnEvalDetectorName(r.detector)},
          {"grasps", r.grasps},
          {"top_quality", r.top ? nlohmann::json(r.top->quality) : nlohmann::json(nullptr)},
          {"top_grasp", r.top ? graspJson(*r.top) : nlohmann::json(nullptr)},
          {"target_object", r.target_object},
          {"outcome", vgnEvalOutcomeName(r.outcome)},
          {"judge_detail", r.judge_detail},
          {"reference_success", r.reference_success},
          {"reference_detail", r.reference_detail},
          {"detection_ms", r.detection_ms}};
}

nlohmann::json toJson(const VgnEvalSummaryRow& r) {
  return {{"detector", vgnEvalDetectorName(r.detector)},
          {"views", r.views},
          {"scenes", r.scenes},
          {"with_grasp", r.with_grasp},
          {"successes", r.successes},
          {"slipped", r.slipped},
          {"collided", r.collided},
          {"missed", r.missed},
          {"success_rate", number(r.successRate())},
          {"success_rate_with_grasp", number(r.successRateWithGrasp())},
          {"no_grasp_rate", number(r.noGraspRate())},
          {"reference_successes", r.reference_successes},
          {"reference_success_rate", number(r.referenceSuccessRate())},
          {"mean_detection_ms", number(r.mean_detection_ms)},
          {"p50_detection_ms", number(r.p50_detection_ms)}};
}

nlohmann::json vgnEvalJson(const VgnEvalConfig& config, const VgnEvalRun& run,
                           const std::vector<VgnEvalSummaryRow>& rows) {
  nlohmann::json summary = nlohmann::json::array(), records = nlohmann::json::array();
  for (const VgnEvalSummaryRow& r : rows) summary.push_back(toJson(r));
  for (const VgnEvalRecord& r : run.records) records.push_back(toJson(r));
  return {{"format", kFormat},     {"commit", buildCommit()}, {"config", configJson(config, run)},
          {"seconds", run.seconds}, {"summary", summary},      {"records", records}};
}

void writeVgnEvalJson(const std::string& path, const nlohmann::json& doc) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  writeFileAtomically(path, doc.dump(1) + "\n");
}

}  // namespace apm::experiments
