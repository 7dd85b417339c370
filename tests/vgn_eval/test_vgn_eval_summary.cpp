// The table's numbers from records: rates of all scenes and of those with a grasp, the median.
#include <cmath>

#include <gtest/gtest.h>

#include "apm/experiments/vgn_eval_summary.hpp"

namespace apm::experiments {
namespace {

VgnEvalRecord record(VgnEvalDetector d, int views, VgnEvalOutcome outcome, double ms,
                     bool reference_success = false) {
  VgnEvalRecord r;
  r.detector = d;
  r.views = views;
  r.outcome = outcome;
  r.reference_success = reference_success;
  r.grasps = outcome == VgnEvalOutcome::NoGrasp ? 0 : 3;
  r.detection_ms = ms;
  return r;
}

TEST(VgnEvalSummary, RatesAndMedianPerDetectorAndViewCount) {
  using D = VgnEvalDetector;
  using O = VgnEvalOutcome;
  VgnEvalConfig config;
  config.view_counts = {1, 6};
  config.detectors = {D::Geometric, D::Vgn};
  const std::vector<VgnEvalRecord> records = {
      record(D::Geometric, 1, O::Success, 10, true), record(D::Geometric, 1, O::NoGrasp, 30),
      record(D::Geometric, 1, O::Collided, 20, true), record(D::Geometric, 1, O::Success, 40, true),
      record(D::Vgn, 1, O::Slipped, 5),         record(D::Vgn, 6, O::Missed, 7),
      record(D::Geometric, 6, O::NoGrasp, 1)};
  const std::vector<VgnEvalSummaryRow> rows = summarizeVgnEval(config, records);
  ASSERT_EQ(rows.size(), 4u);
  const VgnEvalSummaryRow& g1 = rows[0];
  EXPECT_EQ(g1.detector, D::Geometric);
  EXPECT_EQ(g1.views, 1);
  EXPECT_EQ(g1.scenes, 4u);
  EXPECT_EQ(g1.with_grasp, 3u);
  EXPECT_EQ(g1.successes, 2u);
  EXPECT_EQ(g1.collided, 1u);
  EXPECT_DOUBLE_EQ(g1.successRate(), 0.5);
  EXPECT_DOUBLE_EQ(g1.successRateWithGrasp(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(g1.noGraspRate(), 0.25);
  EXPECT_EQ(g1.reference_successes, 3u);  // a collided approach can succeed when teleported
  EXPECT_DOUBLE_EQ(g1.referenceSuccessRate(), 0.75);
  EXPECT_EQ(rows[1].reference_successes, 0u);
  EXPECT_DOUBLE_EQ(g1.mean_detection_ms, 25.0);
  EXPECT_DOUBLE_EQ(g1.p50_detection_ms, 25.0);  // (20 + 30) / 2
  EXPECT_EQ(rows[1].slipped, 1u);
  EXPECT_EQ(rows[2].detector, D::Geometric);
  EXPECT_EQ(rows[2].views, 6);
  EXPECT_TRUE(std::isnan(rows[2].successRateWithGrasp()));  // no grasp at all
  EXPECT_DOUBLE_EQ(rows[2].noGraspRate(), 1.0);
  EXPECT_EQ(rows[3].missed, 1u);
  const std::string table = formatVgnEvalTable(rows);
  EXPECT_NE(table.find("geometric"), std::string::npos);
  EXPECT_NE(table.find("50.0%"), std::string::npos);
  EXPECT_NE(table.find("reference criterion"), std::string::npos);
  EXPECT_NE(table.find("75.0%"), std::string::npos);
}

}  // namespace
}  // namespace apm::experiments
