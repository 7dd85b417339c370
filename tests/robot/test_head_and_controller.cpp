// Head pointing (target at the image centre) and the camera velocity controller.
#include <gtest/gtest.h>

#include <iostream>

#include <cmath>
#include <numbers>

#include "apm/core/random.hpp"
#include "robot_test_util.hpp"
#include "apm/robot/camera_velocity_controller.hpp"
#include "apm/robot/head_pointing.hpp"

using namespace apm::robot;

namespace {
using apm::robot::test::model;
}  // namespace

TEST(HeadPointing, TargetLandsAtImageCentre) {
  auto m = model();
  ASSERT_TRUE(m);
  apm::core::Rng rng(3);
  const apm::core::CameraIntrinsics K;
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const apm::core::Pose2 base{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)};
    const double torso = rng.uniform(0.0, 0.35);
    const double bearing = rng.uniform(-1.2, 1.2), dist = rng.uniform(0.8, 4.0);
    const double yaw = base.yaw_rad + bearing;
    // Heights chosen so the needed tilt stays inside [-1.05, 0.79] rad.
    const Eigen::Vector3d p_W(base.x_m + dist * std::cos(yaw), base.y_m + dist * std::sin(yaw),
                              rng.uniform(0.3, 1.5));
    const HeadPointingResult r = pointHead(*m, base, torso, p_W);
    ASSERT_TRUE(r.ok()) << r.reason;
    const Eigen::Vector3d p_C = m->T_W_C(base, torso, r.pan_rad, r.tilt_rad).inverse() * p_W;
    ASSERT_GT(p_C.z(), 0.0);
    const double u = K.fx_px * p_C.x() / p_C.z() + K.cx_px;
    const double v = K.fy_px * p_C.y() / p_C.z() + K.cy_px;
    EXPECT_LT(std::abs(u - K.cx_px), 1.0);
    EXPECT_LT(std::abs(v - K.cy_px), 1.0);
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST(HeadPointing, ReportsOutOfRangeWithinLimits) {
  auto m = model();
  ASSERT_TRUE(m);
  const apm::core::Pose2 base;
  const auto& j = m->headChain().joints();
  // Behind the robot: pan would need about pi.
  HeadPointingResult r = pointHead(*m, base, 0.0, {-2.0, 0.1, 1.0});
  EXPECT_EQ(r.status, HeadPointingStatus::OutOfRange) << toString(r.status);
  EXPECT_LE(std::abs(r.pan_rad), j[1].upper + 1e-12);
  EXPECT_FALSE(r.reason.empty());
  // Straight above: tilt beyond 0.785.
  r = pointHead(*m, base, 0.0, {0.6, 0.0, 3.5});
  EXPECT_EQ(r.status, HeadPointingStatus::OutOfRange);
  EXPECT_LE(r.tilt_rad, j[2].upper + 1e-12);
  EXPECT_EQ(pointHead(*m, base, 0.0, {0.25, 0.02, 1.07}).status, HeadPointingStatus::TooClose);
}

TEST(CameraVelocityController, ConvergesToTargetCameraPoseWithinBounds) {
  auto m = model();
  ASSERT_TRUE(m);
  CameraVelocityControllerConfig config;
  CameraVelocityController controller(*m, config);
  const Eigen::Isometry3d target = m->T_W_C({1.0, 0.5, 0.7}, 0.25, 0.3, -0.4);
  HeadBaseState s;
  const double dt = 0.02;
  double t = 0.0;
  for (; t < 40.0; t += dt) {
    const HeadBaseVelocity v = controller.command(s, target);
    ASSERT_LE(std::abs(v.vx_mps), config.max_base_linear_mps + 1e-12);
    ASSERT_LE(std::abs(v.vy_mps), config.max_base_linear_mps + 1e-12);
    ASSERT_LE(std::abs(v.wz_radps), config.max_base_angular_radps + 1e-12);
    ASSERT_LE(std::abs(v.torso_mps), config.max_torso_mps + 1e-12);
    ASSERT_LE(std::abs(v.pan_radps), config.max_head_radps + 1e-12);
    ASSERT_LE(std::abs(v.tilt_radps), config.max_head_radps + 1e-12);
    s = controller.integrate(s, v, dt);
    const Eigen::Isometry3d T = m->T_W_C(s.base, s.torso_m, s.pan_rad, s.tilt_rad);
    if ((T.translation() - target.translation()).norm() < 1e-3 &&
        Eigen::AngleAxisd(T.linear() * target.linear().transpose()).angle() < 1e-3 &&
        std::abs(s.pan_rad) < 0.05)
      break;
  }
  std::cout << "camera controller converged in " << t << " s, pan " << s.pan_rad << " rad\n";
  EXPECT_LT(t, 40.0);
  // The redundancy (base yaw vs pan) is resolved toward a centred head.
  EXPECT_LT(std::abs(s.pan_rad), 0.05);
}

TEST(CameraVelocityController, HoldsStillAtTheTarget) {
  auto m = model();
  ASSERT_TRUE(m);
  CameraVelocityController controller(*m);
  HeadBaseState s;
  s.base = {0.3, -0.2, 0.4};
  s.torso_m = 0.1;
  s.tilt_rad = -0.3;
  const HeadBaseVelocity v =
      controller.command(s, m->T_W_C(s.base, s.torso_m, s.pan_rad, s.tilt_rad));
  EXPECT_LT(std::abs(v.vx_mps) + std::abs(v.vy_mps) + std::abs(v.wz_radps) + std::abs(v.torso_mps) +
                std::abs(v.pan_radps) + std::abs(v.tilt_radps),
            1e-9);
}
