// Momentum (paper II-E) against two-goal oscillation, and the deadlock guard.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "apm/core/azimuth_coverage.hpp"
#include "apm/core/momentum.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {
namespace {

// Two goals on opposite sides of the robot: A counter-clockwise (+1), B clockwise (-1), with
// utilities alternating slightly in favour of one then the other (a tie broken by noise).
std::vector<MomentumCandidate> tie(int step) {
  const double eps = 5.0;
  const bool a_better = step % 2 == 0;
  return {{0, 1000.0 + (a_better ? eps : 0.0), +1, 1.0},
          {9, 1000.0 + (a_better ? 0.0 : eps), -1, 1.0}};
}

std::vector<int> run(double momentum, int steps) {
  MomentumSelector sel;
  std::vector<int> ids;
  double azimuth = 0.0;
  for (int s = 0; s < steps; ++s) {
    const auto c = tie(s);
    const int i = sel.select(c, momentum, azimuth);
    ids.push_back(c[static_cast<std::size_t>(i)].id);
    azimuth += 0.1 * c[static_cast<std::size_t>(i)].direction;  // the robot turns as chosen
  }
  return ids;
}

TEST(Momentum, WithoutMomentumTheTieOscillates) {
  const auto ids = run(0.0, 6);
  EXPECT_EQ(ids, (std::vector<int>{0, 9, 0, 9, 0, 9}));
}

TEST(Momentum, MomentumKeepsTheDirection) {
  const auto ids = run(400.0, 6);
  EXPECT_EQ(ids, (std::vector<int>{0, 0, 0, 0, 0, 0}));
}

TEST(Momentum, ClearlyBetterOtherDirectionWins) {
  MomentumSelector sel;
  const std::vector<MomentumCandidate> first{{0, 10.0, +1, 1.0}, {1, 5.0, -1, 1.0}};
  EXPECT_EQ(sel.select(first, 400.0, 0.0), 0);
  const std::vector<MomentumCandidate> second{{0, 10.0, +1, 1.0}, {1, 410.5, -1, 1.0}};
  EXPECT_EQ(sel.select(second, 400.0, 0.1), 1);  // 410.5 > 10 + 400
  const std::vector<MomentumCandidate> third{{0, 10.0, +1, 1.0}, {1, 409.0, -1, 1.0}};
  EXPECT_EQ(sel.select(third, 400.0, 0.2), 1);   // now -1 is the kept direction
}

TEST(Momentum, DeadlockGuardDropsRepeatedChoiceWithoutProgress) {
  MomentumSelector sel;
  const std::vector<MomentumCandidate> c{{3, 10.0, +1, 1.0}, {4, 8.0, +1, 1.0}};
  EXPECT_EQ(sel.select(c, 400.0, 0.5), 0);
  EXPECT_EQ(sel.select(c, 400.0, 0.5 + 0.01), 1);  // turned 0.01 rad < 0.0175, same distance
  EXPECT_TRUE(sel.lastWasDeadlock());
  EXPECT_EQ(sel.select(c, 400.0, 0.6), 0);  // id 4 was last; 3 is fine again
  // Radial progress counts as progress (unless configured as the reference).
  const std::vector<MomentumCandidate> closer{{3, 10.0, +1, 0.7}, {4, 8.0, +1, 1.0}};
  EXPECT_EQ(sel.select(closer, 400.0, 0.6), 0);
  EXPECT_FALSE(sel.lastWasDeadlock());
  MomentumConfig ref;
  ref.deadlock_min_progress_m = 0.0;
  MomentumSelector strict(ref);
  EXPECT_EQ(strict.select(c, 400.0, 0.5), 0);
  EXPECT_EQ(strict.select(closer, 400.0, 0.5), 1);
}

TEST(Momentum, TurnDirectionFromPathMiddle) {
  const Eigen::Vector2d target(0.0, 0.0), robot(2.0, 0.0);
  const std::vector<Eigen::Vector2d> ccw{{2.0, 0.0}, {1.5, 0.5}, {0.0, 1.0}};
  const std::vector<Eigen::Vector2d> cw{{2.0, 0.0}, {1.5, -0.5}, {0.0, -1.0}};
  EXPECT_EQ(turnDirection(ccw, robot, target), 1);
  EXPECT_EQ(turnDirection(cw, robot, target), -1);
}

TEST(AzimuthCoverage, UnwrapsAcrossPi) {
  AzimuthCoverage cov;
  const double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(cov.add(pi - 0.1), 0.0);
  EXPECT_NEAR(cov.add(-pi + 0.1), 0.2, 1e-12);  // crossed +-pi counter-clockwise
  EXPECT_NEAR(cov.add(pi - 0.3), 0.4, 1e-12);   // back 0.4 rad clockwise of the last
  EXPECT_NEAR(cov.coverage_rad(), 0.4, 1e-12);
}

}  // namespace
}  // namespace apm::core
