#include <gtest/gtest.h>

#include <cmath>

#include "apm/sim/head_camera_model.hpp"

namespace apm::sim {
namespace {

TEST(HeadCameraModel, ZeroPoseMatchesUrdfCheck) {
  // tiago-dual.md: at zero the optical frame is at (0.2158, 0.022, 1.0665 + q_torso) in
  // base_footprint, looking along +x.
  const HeadCameraModel model;
  for (double torso : {0.0, 0.2}) {
    const Eigen::Isometry3d T_B_C = model.baseToCamera(torso, 0.0, 0.0);
    EXPECT_NEAR(T_B_C.translation().x(), 0.2158, 1e-6);
    EXPECT_NEAR(T_B_C.translation().y(), 0.022, 1e-6);
    EXPECT_NEAR(T_B_C.translation().z(), 1.0665 + torso, 1e-6);
    const Eigen::Matrix3d R = T_B_C.linear();
    EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-9));   // optical z forward
    EXPECT_TRUE(R.col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-9));  // x right
    EXPECT_TRUE(R.col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));  // y down
  }
}

TEST(HeadCameraModel, NegativeTiltLooksDown) {
  const HeadCameraModel model;
  const Eigen::Isometry3d T_B_C = model.baseToCamera(0.1, 0.0, -0.5);
  EXPECT_LT(T_B_C.linear().col(2).z(), -0.4);
}

TEST(HeadCameraModel, LookAtPutsPointOnOpticalAxis) {
  const HeadCameraModel model;
  HeadState state;
  state.base = {0.3, -0.2, 0.4};
  state.torso_m = 0.1;
  for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(2.0, 0.5, 0.75), Eigen::Vector3d(1.2, -0.3, 0.4),
                                    Eigen::Vector3d(2.5, 1.5, 1.6)}) {
    const auto solved = model.lookAt(state, p_W);
    ASSERT_TRUE(solved.has_value());
    const Eigen::Vector3d p_C = model.cameraPose(*solved).inverse() * p_W;
    EXPECT_GT(p_C.z(), 0.0);
    EXPECT_NEAR(p_C.x() / p_C.z(), 0.0, 1e-8);
    EXPECT_NEAR(p_C.y() / p_C.z(), 0.0, 1e-8);
  }
}

TEST(HeadCameraModel, LookAtRejectsPointsOutOfRange) {
  const HeadCameraModel model;
  HeadState state;
  EXPECT_FALSE(model.lookAt(state, Eigen::Vector3d(-2.0, 0.0, 0.8)).has_value());  // behind
  EXPECT_FALSE(model.lookAt(state, Eigen::Vector3d(0.5, 0.0, 0.0)).has_value());   // too steep
}

}  // namespace
}  // namespace apm::sim
