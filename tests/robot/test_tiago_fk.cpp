// FK of our TIAGo++ URDF against the positions in shared/reference/tiago-dual.md.
#include <gtest/gtest.h>

#include <iostream>

#include <numbers>

#include "apm/robot/tiago_model.hpp"

using apm::robot::Arm;
using apm::robot::JointVector;
using apm::robot::TiagoModel;

namespace {

std::shared_ptr<const TiagoModel> model() {
  static auto loaded = TiagoModel::load();
  EXPECT_TRUE(loaded.ok()) << loaded.error;
  return loaded.model;
}

JointVector zeroArm() { return JointVector::Zero(apm::robot::kArmDof); }

void expectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol_m) {
  EXPECT_LT((actual - expected).norm(), tol_m) << "actual " << actual.transpose() << " expected "
                                               << expected.transpose();
}

}  // namespace

TEST(TiagoFk, ChainsHaveExpectedJoints) {
  auto m = model();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->headChain().dof(), 3);
  EXPECT_EQ(m->headChain().joints()[1].name, "head_1_joint");
  EXPECT_EQ(m->armChain(Arm::Right).joints()[0].name, "torso_lift_joint");
  EXPECT_EQ(m->armChain(Arm::Right).joints()[7].name, "arm_right_7_joint");
  EXPECT_NEAR(m->torsoUpper(), 0.35, 1e-12);
  EXPECT_NEAR(m->armChain(Arm::Left).joints()[3].upper, 3.9270, 1e-12);
}

TEST(TiagoFk, ZeroPoseMatchesReference) {
  auto m = model();
  ASSERT_TRUE(m);
  expectNear(m->T_B_G(Arm::Right, zeroArm()).translation(), {-0.0574, -1.1351, 0.6865}, 1e-3);
  expectNear(m->T_B_G(Arm::Left, zeroArm()).translation(), {-0.0544, 1.1351, 0.6865}, 1e-3);
  // arm_right_1_link: first moving frame of the arm after the torso.
  std::vector<Eigen::Isometry3d> frames;
  m->armChain(Arm::Right).linkFrames(zeroArm(), frames);
  expectNear(frames[1].translation(), {-0.0364, -0.19, 0.7175}, 1e-3);
  // arm_7_link to grasping frame: 0.1966 m along arm_7 z.
  const Eigen::Isometry3d T_7_G = frames[7].inverse() * frames[8];
  expectNear(T_7_G.translation(), {0.0, 0.0, 0.1966}, 1e-3);
}

TEST(TiagoFk, CameraAtZeroLooksForward) {
  auto m = model();
  ASSERT_TRUE(m);
  for (double torso : {0.0, 0.2}) {
    const Eigen::Isometry3d T_B_C = m->T_B_C(torso, 0.0, 0.0);
    expectNear(T_B_C.translation(), {0.2158, 0.022, 1.0665 + torso}, 1e-3);
    expectNear(T_B_C.linear().col(2), Eigen::Vector3d::UnitX(), 1e-9);   // optical z forward
    expectNear(T_B_C.linear().col(0), -Eigen::Vector3d::UnitY(), 1e-9);  // x right
  }
  // Negative tilt looks down.
  EXPECT_LT(m->T_B_C(0.0, 0.0, -0.5).linear().col(2).z(), -0.4);
}

TEST(TiagoFk, HomePoseMatchesReference) {
  auto m = model();
  ASSERT_TRUE(m);
  JointVector q(apm::robot::kArmDof);
  q << 0.15, -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;
  const Eigen::Vector3d p = m->T_B_G(Arm::Right, q).translation();
  std::cout << "home pose grasping frame (right): " << p.transpose() << "\n";
  expectNear(p, {0.176, -0.218, 0.713}, 1e-3);
}

TEST(TiagoFk, WorldPoseAppliesBase) {
  auto m = model();
  ASSERT_TRUE(m);
  const apm::core::Pose2 base{1.0, 2.0, std::numbers::pi / 2};
  const Eigen::Vector3d p_B = m->T_B_C(0.1, 0.0, 0.0).translation();
  const Eigen::Vector3d p_W = m->T_W_C(base, 0.1, 0.0, 0.0).translation();
  expectNear(p_W, {1.0 - p_B.y(), 2.0 + p_B.x(), p_B.z()}, 1e-12);
}

TEST(TiagoFk, JacobianMatchesFiniteDifferences) {
  auto m = model();
  ASSERT_TRUE(m);
  const auto& chain = m->armChain(Arm::Left);
  JointVector q(8);
  q << 0.1, 0.3, -0.2, 1.0, 0.8, 0.4, -0.3, 0.7;
  Eigen::Isometry3d T;
  apm::robot::Jacobian J;
  chain.forwardWithJacobian(q, T, J);
  EXPECT_LT((T.matrix() - chain.forward(q).matrix()).norm(), 1e-12);
  const double h = 1e-6;
  for (int i = 0; i < 8; ++i) {
    JointVector qp = q;
    qp[i] += h;
    const Eigen::Isometry3d Tp = chain.forward(qp);
    const Eigen::Vector3d v = (Tp.translation() - T.translation()) / h;
    const Eigen::AngleAxisd dR(Tp.linear() * T.linear().transpose());
    const Eigen::Vector3d w = dR.axis() * dR.angle() / h;
    EXPECT_LT((v - J.col(i).head<3>()).norm(), 1e-5) << "joint " << i;
    EXPECT_LT((w - J.col(i).tail<3>()).norm(), 1e-5) << "joint " << i;
  }
  EXPECT_GT(apm::robot::yoshikawaManipulability(J), 0.0);
}
