// Arm IK round trips: FK of random in-limit configurations must be solved back.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <chrono>

#include "apm/core/random.hpp"
#include "robot_test_util.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/robot/tiago_model.hpp"

using namespace apm::robot;

namespace {
using apm::robot::test::model;
JointVector randomConfig(const KinematicChain& chain, apm::core::Rng& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i)
    q[i] = rng.uniform(chain.joints()[static_cast<std::size_t>(i)].lower,
                       chain.joints()[static_cast<std::size_t>(i)].upper);
  return q;
}
}  // namespace

TEST(IkSolver, RoundTripsThousandRandomPoses) {
  auto m = model();
  ASSERT_TRUE(m);
  apm::core::Rng rng(42);
  int success = 0, total = 0;
  std::vector<double> times_us;
  for (Arm arm : kArms) {
    const auto& chain = m->armChain(arm);
    IkSolver solver(chain);
    for (int k = 0; k < 500; ++k) {
      const JointVector q_true = randomConfig(chain, rng);
      const Eigen::Isometry3d T_target = chain.forward(q_true);
      JointVector seed = JointVector::Zero(chain.dof());
      seed = chain.clampToLimits(seed);
      const auto t0 = std::chrono::steady_clock::now();
      const IkResult r = solver.solve(T_target, seed, rng);
      times_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      ++total;
      if (!r.ok()) continue;
      ++success;
      EXPECT_TRUE(chain.withinLimits(r.q));
      const Eigen::Isometry3d T = chain.forward(r.q);
      EXPECT_LE((T.translation() - T_target.translation()).norm(), 1e-3 + 1e-9);
      EXPECT_LE(Eigen::AngleAxisd(T.linear() * T_target.linear().transpose()).angle(), 1e-2 + 1e-9);
    }
  }
  std::sort(times_us.begin(), times_us.end());
  std::cout << "IK success " << success << "/" << total << ", median "
            << times_us[times_us.size() / 2] << " us, p95 " << times_us[times_us.size() * 95 / 100]
            << " us\n";
  EXPECT_GE(success, total * 99 / 100);
}

TEST(IkSolver, LockedTorsoStaysAtSeed) {
  auto m = model();
  ASSERT_TRUE(m);
  const auto& chain = m->armChain(Arm::Left);
  apm::core::Rng rng(7);
  JointVector q_true(8);
  q_true << 0.2, 0.4, 0.3, 1.2, 1.0, 0.5, 0.3, -0.4;
  JointVector seed = JointVector::Zero(8);
  seed[0] = 0.2;
  const IkResult r = IkSolver(chain).solve(chain.forward(q_true), seed, rng, 1U);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_DOUBLE_EQ(r.q[0], 0.2);
}

TEST(IkSolver, UnreachableTargetReportsWhy) {
  auto m = model();
  ASSERT_TRUE(m);
  const auto& chain = m->armChain(Arm::Right);
  apm::core::Rng rng(1);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 1.0);
  IkConfig config;
  config.max_attempts = 3;
  const IkResult r = IkSolver(chain, config).solve(far, JointVector::Zero(8), rng);
  EXPECT_EQ(r.status, IkStatus::NotConverged);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(chain.withinLimits(r.q));
  JointVector bad = JointVector::Zero(8);
  bad[0] = 1.0;  // torso beyond 0.35 m
  EXPECT_EQ(IkSolver(chain).solve(far, bad, rng).status, IkStatus::InvalidInput);
}
