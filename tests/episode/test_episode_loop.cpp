// The episode loop against a scripted robot port and a scripted policy: what it commands, what
// it records, and how it ends, without a simulator.
#include <gtest/gtest.h>

#include <deque>
#include <thread>

#include "apm/experiments/episode_loop.hpp"

namespace apm::experiments {
namespace {

using core::DecisionKind;
using core::GraspOutcome;

struct ScriptedRobot final : core::RobotPort {
  std::deque<core::GraspReport> grasps;  // popped per executeGrasp
  std::vector<core::Pose2> moves;        // every commanded base pose
  int observations = 0;
  bool halted = false;

  core::Observation observe() override {
    ++observations;
    return {};
  }
  core::MotionReport moveBase(const core::Pose2& base_W, const Eigen::Vector3d&) override {
    if (halted) return {core::MotionStatus::Stopped, 0.0, "halted"};
    moves.push_back(base_W);
    return {core::MotionStatus::Arrived, 0.25, ""};
  }
  core::GraspReport executeGrasp(const core::Pose2&, const core::Grasp&) override {
    if (halted) return {{GraspOutcome::Stopped, ""}, {GraspOutcome::Stopped, ""}, 0.0};
    core::GraspReport r = grasps.front();
    grasps.pop_front();
    return r;
  }
  void stop() override { halted = true; }
  bool stopped() const override { return halted; }
};

struct ScriptedPolicy final : core::Policy {
  std::deque<DecisionKind> script;  // then Move forever
  int forgot = 0;
  core::Decision step(const core::Observation&, core::StepSnapshot& out) override {
    out.timings.total_ms = 2.0;
    core::Decision d;
    d.kind = script.empty() ? DecisionKind::Move : script.front();
    if (!script.empty()) script.pop_front();
    d.next_base_W = {1.0, 0.0, 0.0};
    d.grasp.quality = 0.9;
    if (d.kind == DecisionKind::Abort) d.abort_reason = core::AbortReason::NoPath;
    return d;
  }
  void reset() override {}
  void forgetTarget() override { ++forgot; }
  std::string name() const override { return "scripted"; }
};

core::GraspReport report(GraspOutcome reference, GraspOutcome physical) {
  return {{physical, "physical says"}, {reference, "reference says"}, 0.1};
}

const Eigen::Vector3d kTarget{2.0, 0.0, 0.6};

TEST(EpisodeLoop, MovesUntilTheViewBudgetIsSpent) {
  ScriptedRobot robot;
  ScriptedPolicy policy;
  EpisodeLoop loop(robot, policy, kTarget, {3, 0.5, SuccessCriterion::Reference});
  loop.runToEnd();
  EXPECT_TRUE(loop.finished());
  EXPECT_FALSE(loop.step());  // nothing after the end
  EXPECT_EQ(robot.observations, 3);
  EXPECT_EQ(loop.result().views, 3);
  EXPECT_EQ(loop.result().outcome, EpisodeOutcome::Abort);
  EXPECT_EQ(loop.result().detail, "view budget of 3 spent");
  EXPECT_DOUBLE_EQ(loop.result().base_distance_m, 0.75);
  EXPECT_DOUBLE_EQ(loop.result().plan_ms_mean, 2.0);
}

TEST(EpisodeLoop, AFailedGraspForgetsTheTargetBacksOffAndRetries) {
  ScriptedRobot robot;
  robot.grasps = {report(GraspOutcome::Slipped, GraspOutcome::Collided),
                  report(GraspOutcome::Success, GraspOutcome::Slipped)};
  ScriptedPolicy policy;
  policy.script = {DecisionKind::Grasp, DecisionKind::Move, DecisionKind::Grasp};
  EpisodeLoop loop(robot, policy, kTarget, {30, 0.5, SuccessCriterion::Reference});
  loop.runToEnd();
  const EpisodeResult& r = loop.result();
  EXPECT_EQ(r.outcome, EpisodeOutcome::Success);
  EXPECT_EQ(r.detail, "reference says");
  EXPECT_EQ(r.steps, 3);
  ASSERT_EQ(r.attempts.size(), 2U);
  EXPECT_EQ(r.attempts[0].step, 0);
  EXPECT_EQ(r.attempts[0].reference, EpisodeOutcome::Slipped);
  EXPECT_EQ(r.attempts[0].physical, EpisodeOutcome::Collided);
  EXPECT_EQ(r.attempts[1].step, 2);
  EXPECT_EQ(policy.forgot, 1);
  // The back-off: 0.5 m straight away from the target, facing it.
  ASSERT_GE(robot.moves.size(), 1U);
  EXPECT_NEAR(robot.moves[0].x_m, 0.5, 1e-12);
  EXPECT_NEAR(robot.moves[0].y_m, 0.0, 1e-12);
  EXPECT_NEAR(robot.moves[0].yaw_rad, 0.0, 1e-12);
}

TEST(EpisodeLoop, TheDecidingCriterionChoosesAndAnIkFailureGoesOn) {
  ScriptedRobot robot;
  robot.grasps = {report(GraspOutcome::NoIk, GraspOutcome::NoIk),
                  report(GraspOutcome::Success, GraspOutcome::Missed)};
  ScriptedPolicy policy;
  policy.script = {DecisionKind::Grasp, DecisionKind::Grasp};
  EpisodeLoop loop(robot, policy, kTarget, {3, 0.5, SuccessCriterion::Physical});
  loop.runToEnd();
  const EpisodeResult& r = loop.result();
  EXPECT_EQ(policy.forgot, 1);  // only after the executed (missed) grasp
  EXPECT_EQ(r.attempts.size(), 2U);
  EXPECT_EQ(r.outcome, EpisodeOutcome::Missed);  // the last executed failure, physical's verdict
  EXPECT_EQ(r.detail, "physical says; then view budget of 3 spent");
}

TEST(EpisodeLoop, AnAbortEndsTheEpisode) {
  ScriptedRobot robot;
  ScriptedPolicy policy;
  policy.script = {DecisionKind::Move, DecisionKind::Abort};
  EpisodeLoop loop(robot, policy, kTarget, {30, 0.5, SuccessCriterion::Reference});
  loop.runToEnd();
  EXPECT_EQ(loop.result().steps, 2);
  EXPECT_EQ(loop.result().outcome, EpisodeOutcome::Abort);
  EXPECT_EQ(loop.result().detail, "policy aborted: NoPath");
}

TEST(EpisodeLoop, StopHaltsTheRobotAndEndsTheEpisode) {
  ScriptedRobot robot;
  ScriptedPolicy policy;
  EpisodeLoop loop(robot, policy, kTarget, {30, 0.5, SuccessCriterion::Reference});
  EXPECT_TRUE(loop.step());
  std::thread stopper([&] { loop.stop(); });
  stopper.join();
  EXPECT_TRUE(robot.halted);
  EXPECT_FALSE(loop.step());
  EXPECT_TRUE(loop.finished());
  EXPECT_TRUE(loop.stoppedByUser());
  EXPECT_EQ(robot.observations, 1);
  EXPECT_EQ(loop.result().outcome, EpisodeOutcome::Abort);
  EXPECT_EQ(loop.result().detail, "stopped after 1 steps");
}

TEST(EpisodeLoop, ARobotThatHaltedItselfEndsTheEpisode) {
  ScriptedRobot robot;
  robot.halted = true;  // e.g. its own emergency stop
  ScriptedPolicy policy;
  policy.script = {DecisionKind::Grasp};
  EpisodeLoop loop(robot, policy, kTarget, {30, 0.5, SuccessCriterion::Reference});
  EXPECT_FALSE(loop.step());  // halted before the first step
  EXPECT_EQ(robot.observations, 0);
  EXPECT_TRUE(loop.result().attempts.empty());
  EXPECT_FALSE(loop.stoppedByUser());
}

}  // namespace
}  // namespace apm::experiments
