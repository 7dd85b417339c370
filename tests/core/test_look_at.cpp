#include <gtest/gtest.h>

#include <stdexcept>

#include "apm/core/look_at.hpp"

namespace apm::core {
namespace {

TEST(LookAtCameraPose, OpticalAxisHitsTargetWithLevelHorizon) {
  const Eigen::Vector3d eye(0.3, -1.2, 1.3), target(1.5, 0.4, 0.75);
  const Eigen::Isometry3d T_W_C = lookAtCameraPose(eye, target);
  const Eigen::Vector3d p_C = T_W_C.inverse() * target;
  EXPECT_NEAR(p_C.x(), 0.0, 1e-12);
  EXPECT_NEAR(p_C.y(), 0.0, 1e-12);
  EXPECT_NEAR(p_C.z(), (target - eye).norm(), 1e-12);
  EXPECT_NEAR(T_W_C.linear().col(0).z(), 0.0, 1e-12);  // x level
  EXPECT_LT(T_W_C.linear().col(1).z(), 0.0);           // y has a downward component
  EXPECT_NEAR(T_W_C.linear().determinant(), 1.0, 1e-12);
}

TEST(LookAtCameraPose, LookingAlongPlusXHasRightEqualMinusY) {
  const Eigen::Isometry3d T = lookAtCameraPose({0, 0, 1}, {2, 0, 1});
  EXPECT_TRUE(T.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(T.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST(LookAtCameraPose, RejectsDegenerateViews) {
  EXPECT_THROW(lookAtCameraPose({1, 1, 1}, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(lookAtCameraPose({1, 1, 2}, {1, 1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace apm::core
