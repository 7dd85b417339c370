// The executability check's shortcuts against the plain check they replace: an arm whose wrist is
// out of reach (TiagoExecutability::wristOutOfReach) is skipped before its IK, and tied arms are
// tried nearer-wrist first. Both must leave every answer as it was: IK for each arm, right first.
#include <gtest/gtest.h>

#include <vector>

#include "apm/core/random.hpp"
#include "apm/robot/tiago_executability.hpp"
#include "apm/robot/tiago_reachability.hpp"
#include "robot_test_util.hpp"

namespace apm::robot {
namespace {

// The check as it was: both arms in a fixed order, every IK run (no map: both arms rated 1).
bool referenceExecutable(const TiagoModel& model, const TiagoExecutability& exec,
                         const TiagoExecutabilityConfig& config, const Eigen::Isometry3d& T_W_G,
                         const core::Pose2& base, const core::ObservedWorld& world) {
  Eigen::Isometry3d T_W_T = T_W_G;
  T_W_T.linear() = T_W_G.linear() * tiagoFromVgnGraspRotation();
  const Eigen::Isometry3d T_B_T = base.toIsometry().inverse() * T_W_T;
  for (const Arm arm : {Arm::Right, Arm::Left}) {
    if (exec.wristTouches(arm, T_W_T, world)) continue;
    const IkSolver ik(model.armChain(arm), config.ik);
    core::Rng rng(config.seed);
    JointVector seed(kArmDof);
    seed(0) = 0.5 * (model.torsoLower() + model.torsoUpper());
    seed.tail(7) = tiagoHomeArmJoints();
    const IkResult solved = ik.solve(T_B_T, seed, rng);
    if (!solved.ok()) continue;
    if (!exec.armTouches(arm, solved.q, base, world)) return true;
    JointVector high = solved.q;
    high(0) = model.torsoUpper();
    const IkResult raised = ik.solve(T_B_T, high, rng, 1U);
    if (raised.ok() && !exec.armTouches(arm, raised.q, base, world)) return true;
  }
  return false;
}

Eigen::Isometry3d randomGrasp(core::Rng& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                             rng.uniform(-1, 1));
  T.linear() = q.normalized().toRotationMatrix();
  // In front of and beside the base, from well within to well beyond the arms' reach.
  T.translation() = Eigen::Vector3d(rng.uniform(-0.3, 1.4), rng.uniform(-1.2, 1.2),
                                    rng.uniform(0.2, 1.3));
  return T;
}

// Every pose the arm reaches (tip poses of random in-limit configurations, and poses within the
// IK's tolerances of them) is in reach.
TEST(TiagoExecutabilityReach, ReachedPosesAreNeverOutOfReach) {
  const auto model = test::model();
  const TiagoExecutabilityConfig config;
  const TiagoExecutability exec(model, nullptr, config);
  core::Rng rng(5);
  for (const Arm arm : {Arm::Left, Arm::Right}) {
    const KinematicChain& chain = model->armChain(arm);
    for (int trial = 0; trial < 2000; ++trial) {
      JointVector q(kArmDof);
      for (int i = 0; i < kArmDof; ++i)
        q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
      Eigen::Isometry3d T = chain.forward(q);
      ASSERT_FALSE(exec.wristOutOfReach(arm, T)) << armName(arm) << " trial " << trial;
      // The pose moved by the position tolerance and turned by the orientation tolerance.
      const Eigen::Vector3d axis = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1),
                                                   rng.uniform(-1, 1)).normalized();
      T.linear() = Eigen::AngleAxisd(config.ik.orientation_tolerance_rad, axis) * T.linear();
      T.translation() += config.ik.position_tolerance_m * axis;
      ASSERT_FALSE(exec.wristOutOfReach(arm, T)) << armName(arm) << " trial " << trial;
    }
  }
}

// Where the shortcut fires, the IK it skips fails; and the answers equal the plain check's, on
// grasps from within to far beyond reach, with and without a table in the way.
TEST(TiagoExecutabilityReach, SameAnswersAsTheUnprunedCheck) {
  const auto model = test::model();
  const TiagoExecutabilityConfig config;
  const TiagoExecutability exec(model, nullptr, config);
  core::ObservedWorld table;
  table.boxes_W.push_back({{0.45, -0.8, 0.46}, {1.3, 0.8, 0.50}});
  const core::ObservedWorld free_space;
  core::Rng rng(17);
  int pruned = 0, executable = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Isometry3d T_W_G = randomGrasp(rng);
    const core::Pose2 base{rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.5, 0.5)};
    const core::ObservedWorld& world = trial % 2 == 0 ? table : free_space;
    Eigen::Isometry3d T_W_T = T_W_G;
    T_W_T.linear() = T_W_G.linear() * tiagoFromVgnGraspRotation();
    const Eigen::Isometry3d T_B_T = base.toIsometry().inverse() * T_W_T;
    for (const Arm arm : {Arm::Left, Arm::Right}) {
      if (!exec.wristOutOfReach(arm, T_B_T)) continue;
      ++pruned;
      core::Rng ik_rng(config.seed);
      JointVector seed(kArmDof);
      seed(0) = 0.5 * (model->torsoLower() + model->torsoUpper());
      seed.tail(7) = tiagoHomeArmJoints();
      EXPECT_FALSE(IkSolver(model->armChain(arm), config.ik).solve(T_B_T, seed, ik_rng).ok())
          << armName(arm) << " trial " << trial;
    }
    const bool expected = referenceExecutable(*model, exec, config, T_W_G, base, world);
    EXPECT_EQ(exec.executable(T_W_G, base, world), expected) << "trial " << trial;
    executable += expected;
  }
  // The sample exercises both the shortcut and both answers.
  EXPECT_GT(pruned, trials / 4);
  EXPECT_GT(executable, 10);
  EXPECT_LT(executable, trials - 10);
}

}  // namespace
}  // namespace apm::robot
