// The TIAGo++ executability check against an observed world: a low side grasp over a table top
// is rejected when the arm's IK solution crosses the table and accepted with the table lower or
// absent.
#include <gtest/gtest.h>

#include <vector>

#include "apm/robot/tiago_executability.hpp"
#include "robot_test_util.hpp"

namespace apm::robot {
namespace {

const core::Pose2 kBase{0.0, 0.0, 0.0};

// A side grasp in front of the right arm: approach +x, closing axis horizontal (y), centre
// height_m above the floor (VGN convention: z = approach, y = closing).
Eigen::Isometry3d sideGrasp(double height_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = -Eigen::Vector3d::UnitZ();
  T.linear().col(1) = Eigen::Vector3d::UnitY();
  T.linear().col(2) = Eigen::Vector3d::UnitX();
  T.translation() = Eigen::Vector3d(0.70, -0.20, height_m);
  return T;
}

// A table top reaching from near the robot to past the grasp, its top at top_m.
core::ObservedWorld tableAt(double top_m) {
  core::ObservedWorld w;
  w.boxes_W.push_back({{0.35, -0.8, top_m - 0.04}, {1.2, 0.8, top_m}});
  return w;
}

TEST(TiagoExecutability, ForearmOverTheTableTopIsNotExecutable) {
  const TiagoExecutability exec(test::model(), nullptr);
  const Eigen::Isometry3d grasp = sideGrasp(0.80);
  ASSERT_TRUE(exec.executable(grasp, kBase, core::ObservedWorld{}))  // the grasp has an IK
      << "no IK solution in free space";
  // The grasp centre 3 cm above the table: the wrist (4 cm capsules) must pass through it.
  EXPECT_FALSE(exec.executable(grasp, kBase, tableAt(0.77)));
  // The same grasp with the table 30 cm lower: free.
  EXPECT_TRUE(exec.executable(grasp, kBase, tableAt(0.50)));
}

TEST(TiagoExecutability, ObservedVoxelsOnTheArmBlockIt) {
  const TiagoExecutability exec(test::model(), nullptr);
  const Eigen::Isometry3d grasp = sideGrasp(0.80);
  // A wall of voxels 20 cm behind the grasp centre, across the arm's way in.
  core::ObservedWorld w;
  w.occupied_radius_m = 0.00375;
  for (double y = -0.6; y <= 0.2; y += 0.0075)
    for (double z = 0.6; z <= 1.2; z += 0.0075) w.occupied_W.emplace_back(0.50, y, z);
  EXPECT_FALSE(exec.executable(grasp, kBase, w));
  w.occupied_W.clear();
  EXPECT_TRUE(exec.executable(grasp, kBase, w));
}

// The wrist checked before IK is the one the arm's FK puts there, in any configuration.
TEST(TiagoExecutability, WristFromTheGraspMatchesTheArm) {
  const auto model = test::model();
  const TiagoExecutability exec(model, nullptr);
  core::Rng rng(11);
  for (const Arm arm : {Arm::Left, Arm::Right}) {
    const KinematicChain& chain = model->armChain(arm);
    for (int trial = 0; trial < 20; ++trial) {
      JointVector q(kArmDof);
      for (int i = 0; i < kArmDof; ++i) q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
      std::vector<Eigen::Isometry3d> frames;
      chain.linkFrames(q, frames);
      core::ObservedWorld w;
      w.occupied_radius_m = 0.001;
      w.occupied_W.push_back(frames[7] * Eigen::Vector3d(0.0, 0.0, 0.035));  // on the wrist axis
      EXPECT_TRUE(exec.wristTouches(arm, frames[8], w)) << armName(arm) << " trial " << trial;
      EXPECT_TRUE(exec.armTouches(arm, q, kBase, w));
      w.occupied_W[0] = frames[8] * Eigen::Vector3d(0.0, 0.0, 0.6);  // far off the wrist
      EXPECT_FALSE(exec.wristTouches(arm, frames[8], w));
    }
  }
}

TEST(TiagoExecutability, SameInputsSameAnswer) {
  const TiagoExecutability exec(test::model(), nullptr);
  for (double h = 0.55; h <= 1.0; h += 0.09) {
    const bool first = exec.executable(sideGrasp(h), kBase, tableAt(h - 0.05));
    EXPECT_EQ(first, exec.executable(sideGrasp(h), kBase, tableAt(h - 0.05))) << h;
  }
}

}  // namespace
}  // namespace apm::robot
