// Arm planning to a grasp with OMPL + FCL: a box between the arm and the grasp is avoided;
// failures report why.
#include <gtest/gtest.h>

#include <iostream>

#include "robot_test_util.hpp"
#include "apm/robot/arm_planner.hpp"

using namespace apm::robot;

namespace {
using apm::robot::test::model;
JointVector homeArm() {
  JointVector q(7);
  q << -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;
  return q;
}
constexpr double kTorso = 0.2;
// Approach along world +x, at table height in front of the right shoulder.
Eigen::Isometry3d graspPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.70, -0.25, 0.90);
  return T;
}
// A box in front of the tucked gripper, below the arm's grasp configuration.
apm::core::Aabb wall() { return {{0.30, -0.45, 0.40}, {0.55, -0.05, 0.78}}; }
}  // namespace

TEST(ArmCollision, HomeIsFreeAndBoxIsSeen) {
  auto m = model();
  ASSERT_TRUE(m);
  auto free_checker = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, {});
  ASSERT_TRUE(free_checker.ok()) << free_checker.error;
  EXPECT_EQ(free_checker.checker->describeCollision(homeArm()), "");
  // The arm stretched sideways at zero is free too; folded into the torso it is not.
  EXPECT_FALSE(free_checker.checker->inCollision(JointVector::Zero(7)));
  // A box around the home gripper position collides.
  JointVector q(8);
  q << kTorso, homeArm();
  const Eigen::Vector3d p = m->T_B_G(Arm::Right, q).translation();
  CollisionScene scene;
  scene.boxes_W.push_back({p - Eigen::Vector3d::Constant(0.03), p + Eigen::Vector3d::Constant(0.03)});
  auto boxed = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, scene);
  ASSERT_TRUE(boxed.ok());
  EXPECT_NE(boxed.checker->describeCollision(homeArm()).find("scene box 0"), std::string::npos);
}

TEST(ArmPlanner, AvoidsBoxBetweenArmAndGrasp) {
  auto m = model();
  ASSERT_TRUE(m);
  CollisionScene scene;
  scene.boxes_W.push_back(wall());
  auto built = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, scene);
  ASSERT_TRUE(built.ok()) << built.error;
  const ArmCollisionChecker& checker = *built.checker;
  apm::core::Rng rng(21);
  ArmPlannerConfig config;
  config.time_budget_s = 10.0;
  const ArmPlan plan = planArmToGrasp(*m, Arm::Right, {}, checker, homeArm(), graspPose(), rng, config);
  ASSERT_TRUE(plan.ok()) << toString(plan.status) << ": " << plan.reason;
  std::cout << "plan: " << plan.path.size() << " waypoints in " << plan.planning_s << " s\n";
  // The direct joint-space line to the pre-grasp would hit the wall: the plan went around it.
  EXPECT_FALSE(segmentFree(checker, plan.path.front(), plan.path[plan.pre_grasp_index], 0.02));
  for (std::size_t i = 0; i + 1 < plan.path.size(); ++i)
    EXPECT_TRUE(segmentFree(checker, plan.path[i], plan.path[i + 1], 0.02)) << "edge " << i;
  EXPECT_LT((plan.path.front() - homeArm()).norm(), 1e-9);
  JointVector q(8);
  q << kTorso, plan.path.back();
  const Eigen::Isometry3d T_G = m->T_B_G(Arm::Right, q);
  EXPECT_LT((T_G.translation() - graspPose().translation()).norm(), 1.01e-3);
  q << kTorso, plan.path[plan.pre_grasp_index];
  const Eigen::Vector3d p_pre = m->T_B_G(Arm::Right, q).translation();
  EXPECT_NEAR((p_pre - graspPose().translation()).dot(-Eigen::Vector3d::UnitX()), 0.05, 2e-3);
}

TEST(ArmPlanner, ReportsFailures) {
  auto m = model();
  ASSERT_TRUE(m);
  apm::core::Rng rng(22);
  ArmPlannerConfig config;
  config.time_budget_s = 0.5;
  config.grasp_ik_candidates = 3;
  auto free_checker = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, {});
  ASSERT_TRUE(free_checker.ok());
  Eigen::Isometry3d far = graspPose();
  far.translation().x() = 2.0;
  EXPECT_EQ(planArmToGrasp(*m, Arm::Right, {}, *free_checker.checker, homeArm(), far, rng, config).status,
            ArmPlanStatus::NoIk);
  // Start in collision: a box on the gripper.
  JointVector q(8);
  q << kTorso, homeArm();
  const Eigen::Vector3d p = m->T_B_G(Arm::Right, q).translation();
  CollisionScene at_start;
  at_start.boxes_W.push_back({p - Eigen::Vector3d::Constant(0.03), p + Eigen::Vector3d::Constant(0.03)});
  auto boxed = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, at_start);
  const ArmPlan start_hit = planArmToGrasp(*m, Arm::Right, {}, *boxed.checker, homeArm(), graspPose(), rng, config);
  EXPECT_EQ(start_hit.status, ArmPlanStatus::StartInCollision);
  EXPECT_NE(start_hit.reason.find("scene box"), std::string::npos) << start_hit.reason;
  // Grasp inside a box.
  CollisionScene at_goal;
  const Eigen::Vector3d g = graspPose().translation();
  at_goal.boxes_W.push_back({g - Eigen::Vector3d::Constant(0.05), g + Eigen::Vector3d::Constant(0.05)});
  auto goal_boxed = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, at_goal);
  EXPECT_EQ(planArmToGrasp(*m, Arm::Right, {}, *goal_boxed.checker, homeArm(), graspPose(), rng, config).status,
            ArmPlanStatus::GoalInCollision);
  JointVector wrong(3);
  EXPECT_EQ(planArmToGrasp(*m, Arm::Right, {}, *free_checker.checker, wrong, graspPose(), rng, config).status,
            ArmPlanStatus::InvalidInput);
}

TEST(ArmPlanner, SameSeedGivesTheSamePlan) {
  // RRTConnect samples through our seeded sampler, so a seed fixes the plan (episodes replay).
  auto m = model();
  ASSERT_TRUE(m);
  CollisionScene scene;
  scene.boxes_W.push_back(wall());
  auto built = ArmCollisionChecker::create(m, Arm::Right, {}, kTorso, scene);
  ASSERT_TRUE(built.ok()) << built.error;
  ArmPlannerConfig config;
  config.time_budget_s = 10.0;
  auto plan_with_seed = [&](std::uint64_t seed) {
    apm::core::Rng rng(seed);
    return planArmToGrasp(*m, Arm::Right, {}, *built.checker, homeArm(), graspPose(), rng, config);
  };
  const ArmPlan a = plan_with_seed(33), b = plan_with_seed(33);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
}
