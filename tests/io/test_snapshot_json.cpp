// A planning step's snapshot as JSON: every part a log, stream or UI reads is there, with names
// and units as documented, and a grasp/abort decision carries its own fields.
#include <gtest/gtest.h>

#include "apm/io/snapshot_json.hpp"

namespace apm::io {
namespace {

core::StepSnapshot sampleSnapshot() {
  core::StepSnapshot s;
  s.step_index = 4;
  s.base_W = {1.0, -2.0, 0.5};
  s.T_W_C.translation() = Eigen::Vector3d(1.0, -2.0, 1.35);
  s.mode = core::GoalMode::Grasp;
  s.covered_azimuth_rad = 0.9;
  core::SnapshotGoal g;
  g.goal.index = 3;
  g.goal.azimuth_rad = 1.0;
  g.path_status = core::PathStatus::Solved;
  s.goals.push_back(g);
  core::SnapshotPath p;
  p.goal_index = 0;
  p.points_W = {{1.0, -2.0}, {1.08, -1.92}};
  p.length_m = 0.113;
  core::SnapshotView v;
  v.ig = 42.0;
  v.dist_m = 0.3;
  p.views.push_back(v);
  p.j_ig = 466.7;
  p.j_exec = 0.5;
  p.utility = 93.8;
  p.best_grasp_index = 0;
  s.paths.push_back(p);
  s.chosen_path = 0;
  core::SnapshotGrasp sg;
  sg.quality = 0.91;
  sg.width_m = 0.05;
  sg.stable = true;
  s.grasps.push_back(sg);
  s.decision.kind = core::DecisionKind::Grasp;
  s.decision.grasp.quality = 0.91;
  s.decision.grasp_index = 0;
  s.timings.ig_ms = 1.5;
  s.timings.total_ms = 6.0;
  return s;
}

TEST(SnapshotJson, CarriesEveryPart) {
  const nlohmann::json j = toJson(sampleSnapshot());
  EXPECT_EQ(j.at("step_index"), 4);
  EXPECT_EQ(j.at("mode"), "grasp");
  EXPECT_DOUBLE_EQ(j.at("base").at("yaw_rad").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("T_W_C").at("position_m").at(2).get<double>(), 1.35);
  EXPECT_DOUBLE_EQ(j.at("T_W_C").at("orientation_wxyz").at(0).get<double>(), 1.0);
  ASSERT_EQ(j.at("goals").size(), 1u);
  EXPECT_EQ(j.at("goals").at(0).at("path_status"), core::toString(core::PathStatus::Solved));
  ASSERT_EQ(j.at("paths").size(), 1u);
  const auto& path = j.at("paths").at(0);
  EXPECT_EQ(path.at("points_m").size(), 2u);
  EXPECT_DOUBLE_EQ(path.at("views").at(0).at("ig").get<double>(), 42.0);
  EXPECT_DOUBLE_EQ(path.at("utility").get<double>(), 93.8);
  EXPECT_EQ(j.at("chosen_path"), 0);
  EXPECT_TRUE(j.at("grasps").at(0).at("stable").get<bool>());
  EXPECT_EQ(j.at("decision").at("kind"), core::toString(core::DecisionKind::Grasp));
  EXPECT_DOUBLE_EQ(j.at("decision").at("grasp").at("quality").get<double>(), 0.91);
  EXPECT_FALSE(j.at("decision").contains("abort_reason"));
  EXPECT_DOUBLE_EQ(j.at("timings_ms").at("ig").get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j.at("timings_ms").at("total").get<double>(), 6.0);
}

TEST(SnapshotJson, AbortNamesItsReasonAndHasNoGrasp) {
  const core::Decision d =
      core::abortDecision(core::AbortReason::ViewBudget, {0, 0, 0}, Eigen::Vector3d(1, 2, 3));
  const nlohmann::json j = toJson(d);
  EXPECT_EQ(j.at("kind"), core::toString(core::DecisionKind::Abort));
  EXPECT_EQ(j.at("abort_reason"), core::toString(core::AbortReason::ViewBudget));
  EXPECT_FALSE(j.contains("grasp"));
  EXPECT_DOUBLE_EQ(j.at("look_at_m").at(1).get<double>(), 2.0);
}

}  // namespace
}  // namespace apm::io
