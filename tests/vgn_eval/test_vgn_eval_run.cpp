// The grasp-level evaluation on three unseen scenes with seeded network weights
// (scripts/vgn/make_reference.py; python3 with torch, APM_PYTHON overrides the interpreter): the
// records are complete and deterministic (two runs, two thread counts), each is what running the
// detector and the judge directly gives, and the file names the weights by their SHA-256.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/experiments/vgn_eval_detectors.hpp"
#include "apm/experiments/vgn_eval_judge.hpp"
#include "apm/experiments/vgn_eval_json.hpp"
#include "apm/experiments/vgn_eval_run.hpp"
#include "apm/experiments/vgn_eval_scene.hpp"
#include "apm/experiments/vgn_eval_summary.hpp"
#include "apm/experiments/vgn_grasp_labelling.hpp"
#include "apm/experiments/vgn_observation.hpp"
#include "apm/io/npy.hpp"
#include "apm/io/vgn_weights.hpp"
#include "apm/sim/grasp_judge.hpp"
#include "../support/python_reference.hpp"

namespace apm::experiments {
namespace {

namespace fs = std::filesystem;

class VgnEvalRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("apm_vgn_eval_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    status_ = apm::test::makeVgnReference(dir_, 5);
    if (status_ != 0) return;
    // Seeded widths lie near 0 voxels, where VGN's width test rejects every voxel; spread them
    // over its range (as make_reference.py does for its post-processing reference) so the learnt
    // detector offers grasps at all.
    core::VgnWeights w = io::readVgnWeights((dir_ / "weights.vgnw").string());
    for (float& x : w.width.weight) x *= 6.0f;
    for (float& x : w.width.bias) x += 5.0f;
    io::writeVgnWeights((dir_ / "spread.vgnw").string(), w);
    config_.weights_path = (dir_ / "spread.vgnw").string();
    config_.out_path = (dir_ / "eval.json").string();
    config_.scenes = 3;
    config_.quality_threshold = 0.5;  // seeded qualities seldom reach 0.8
    config_.threads = 2;
    std::ostringstream log;
    first_ = runVgnEval(config_, log);
    VgnEvalConfig one_thread = config_;
    one_thread.threads = 1;
    second_ = runVgnEval(one_thread, log);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_EQ(status_, 0) << "make_reference.py failed (python3-torch installed?):\n"
                          << io::readFileBytes((dir_ / "log.txt").string());
  }

  static inline fs::path dir_;
  static inline int status_ = -1;
  static inline VgnEvalConfig config_;
  static inline VgnEvalRun first_, second_;
};

TEST_F(VgnEvalRunTest, RecordsComeOnePerSceneViewCountAndDetectorInOrder) {
  ASSERT_EQ(first_.records.size(), 3u * 2u * 2u);
  std::size_t i = 0, vgn_with_grasp = 0;
  for (std::uint64_t scene = 0; scene < 3; ++scene)
    for (const int views : {1, 6})
      for (const VgnEvalDetector d : {VgnEvalDetector::Geometric, VgnEvalDetector::Vgn}) {
        const VgnEvalRecord& r = first_.records[i++];
        EXPECT_EQ(r.scene_index, scene);
        EXPECT_EQ(r.views, views);
        EXPECT_EQ(r.detector, d);
        EXPECT_EQ(r.kind, scene % 2 == 0 ? VgnSceneKind::Pile : VgnSceneKind::Packed);
        EXPECT_GT(r.objects, 0);
        EXPECT_EQ(r.top.has_value(), r.grasps > 0);
        EXPECT_EQ(r.outcome == VgnEvalOutcome::NoGrasp, r.grasps == 0);
        if (r.top) {
          EXPECT_GE(r.top->quality, config_.quality_threshold);
        }
        EXPECT_GE(r.detection_ms, 0.0);
        if (d == VgnEvalDetector::Vgn && r.top) ++vgn_with_grasp;
      }
  EXPECT_GT(vgn_with_grasp, 0u);  // the learnt detector's records are judged too
}

TEST_F(VgnEvalRunTest, TwoRunsOnDifferentThreadCountsAgree) {
  ASSERT_EQ(first_.records.size(), second_.records.size());
  for (std::size_t i = 0; i < first_.records.size(); ++i)
    EXPECT_TRUE(first_.records[i].sameResult(second_.records[i])) << "record " << i;
  EXPECT_EQ(first_.weights_sha256, second_.weights_sha256);
}

// Each record again from scratch: the scene from its seed, the TSDF of its first views, the
// detector built here, the judge called directly (the physical criterion alone, and both).
TEST_F(VgnEvalRunTest, EachRecordIsWhatTheDetectorAndTheJudgeGiveDirectly) {
  core::AntipodalGraspDetectorConfig geometric;
  geometric.quality_threshold = config_.quality_threshold;
  geometric.target_contacts_only = false;
  core::VgnGraspDetectorConfig learnt;
  learnt.postprocess.quality_threshold = config_.quality_threshold;
  const core::AntipodalGraspDetector geometric_detector(geometric);
  const core::VgnGraspDetector learnt_detector(
      std::make_shared<const core::VgnNetwork>(io::readVgnWeights(config_.weights_path)), learnt);
  sim::DepthRenderer renderer(config_.data.camera);
  int successes = 0, reference_successes = 0, judged = 0;
  for (const VgnEvalRecord& r : first_.records) {
    const VgnEvalScene scene =
        makeVgnEvalScene(config_.data, config_.kind, config_.seed, r.scene_index, 6);
    const std::vector<Eigen::Isometry3d> first(scene.views_T_W_C.begin(),
                                               scene.views_T_W_C.begin() + r.views);
    const VgnObservation obs = observeVgnScene(config_.data, scene.workspace, first, renderer);
    const core::Aabb box = vgnWorkspaceBox(config_.data, scene.workspace);
    const std::vector<core::Grasp> grasps = r.detector == VgnEvalDetector::Vgn
                                                ? learnt_detector.detect(obs.grid, box)
                                                : geometric_detector.detect(obs.grid, box);
    ASSERT_EQ(grasps.size(), r.grasps);
    if (grasps.empty()) continue;
    EXPECT_TRUE(grasps.front().T_W_G.isApprox(r.top->T_W_G, 0.0));
    sim::Scene s = scene.workspace.scene;
    s.target_index = nearestVgnObject(config_.data, scene.workspace, grasps.front().T_W_G.translation());
    EXPECT_EQ(s.target_index, r.target_object);
    const sim::GraspJudgeResult direct =
        sim::judgeGrasp(s, grasps.front().T_W_G, grasps.front().width_m);
    const bool success = direct.judgement == sim::GraspJudgement::Success;
    EXPECT_EQ(success, r.outcome == VgnEvalOutcome::Success) << direct.detail;
    EXPECT_EQ(direct.detail, r.judge_detail);
    const sim::GraspJudgements both =
        sim::judgeGraspBothCriteria(s, grasps.front().T_W_G, grasps.front().width_m);
    const bool reference = both.reference.judgement == sim::GraspJudgement::Success;
    EXPECT_EQ(reference, r.reference_success) << both.reference.detail;
    EXPECT_EQ(both.reference.detail, r.reference_detail);
    successes += success ? 1 : 0;
    reference_successes += reference ? 1 : 0;
    ++judged;
  }
  EXPECT_GT(successes, 0);           // a success was among them (not only failures compared)
  EXPECT_GT(judged - successes, 0);  // and a failure
  EXPECT_GT(reference_successes, 0);
}

TEST_F(VgnEvalRunTest, FileHoldsEveryRecordTheSummaryAndTheWeightsDigest) {
  const std::vector<VgnEvalSummaryRow> rows = summarizeVgnEval(config_, first_.records);
  writeVgnEvalJson(config_.out_path, vgnEvalJson(config_, first_, rows));
  const nlohmann::json doc = nlohmann::json::parse(io::readFileBytes(config_.out_path));
  EXPECT_EQ(doc.at("format"), "actpermoma-vgn-eval/2");
  for (const nlohmann::json& record : doc.at("records")) {
    EXPECT_TRUE(record.at("reference_success").is_boolean());
    EXPECT_TRUE(record.at("reference_detail").is_string());
  }
  EXPECT_EQ(doc.at("records").size(), first_.records.size());
  EXPECT_EQ(doc.at("summary").size(), 4u);
  EXPECT_EQ(doc.at("config").at("seed"), 1000000u);
  EXPECT_EQ(doc.at("config").at("weights").at("path"), config_.weights_path);
  EXPECT_FALSE(doc.at("commit").get<std::string>().empty());
  // The digest is sha256sum's.
  const std::string sums = (dir_ / "sums.txt").string();
  ASSERT_EQ(std::system(("sha256sum " + config_.weights_path + " > " + sums).c_str()), 0);
  EXPECT_EQ(io::readFileBytes(sums).substr(0, 64), doc.at("config").at("weights").at("sha256"));
  for (const VgnEvalSummaryRow& row : rows) EXPECT_EQ(row.scenes, 3u);
}

}  // namespace
}  // namespace apm::experiments
