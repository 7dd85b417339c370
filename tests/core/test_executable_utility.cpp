// J_exec over executable grasps (executable_utility.hpp) with fake reachability and
// executability ports: the lazy order, the check budget and the fall-back to zero.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "apm/core/executable_utility.hpp"

namespace apm::core {
namespace {

// R of grasp i is scores[i] from every base yaw (its x coordinate names it).
class FakeReach final : public ReachabilitySource {
 public:
  explicit FakeReach(std::vector<double> scores) : scores_(std::move(scores)) {}
  double score(const Eigen::Isometry3d& T_W_G, const Pose2&) const override {
    return scores_[static_cast<std::size_t>(T_W_G.translation().x())];
  }

 private:
  std::vector<double> scores_;
};

// Accepts the grasps in `ok`; records what it was asked.
class FakeCheck final : public GraspExecutability {
 public:
  explicit FakeCheck(std::set<int> ok) : ok_(std::move(ok)) {}
  bool executable(const Eigen::Isometry3d& T_W_G, const Pose2&, const ObservedWorld&) const override {
    const int g = static_cast<int>(T_W_G.translation().x());
    asked.push_back(g);
    return ok_.count(g) > 0;
  }
  mutable std::vector<int> asked;

 private:
  std::set<int> ok_;
};

std::vector<Grasp> grasps(int n) {
  std::vector<Grasp> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)].T_W_G.translation().x() = i;
  return out;
}

PathUtilityConfig oneYaw() {
  PathUtilityConfig c;
  c.reach_yaw_count = 1;
  return c;
}

TEST(ExecutableUtility, TakesTheBestReachThatIsExecutable) {
  const FakeReach reach({0.5, 0.9, 0.0, 0.7});
  const FakeCheck check({0, 3});  // the best R (grasp 1) is not executable
  ExecCheckStats stats;
  const ExecUtility u = executablePathUtility(reach, check, ObservedWorld{}, grasps(4),
                                              {0.0, 0.0}, {1.0, 0.0}, 2.0, oneYaw(), {}, &stats);
  EXPECT_EQ(u.best_grasp, 3);
  EXPECT_DOUBLE_EQ(u.best_reach, 0.7);
  EXPECT_DOUBLE_EQ(u.j_exec, 0.7 / 2.0);
  EXPECT_EQ(check.asked, (std::vector<int>{1, 3}));  // R order, stops at the first executable
  EXPECT_EQ(stats.checks, 2);
}

TEST(ExecutableUtility, QualityFirstChecksInTheDetectorsOrder) {
  const FakeReach reach({0.0, 0.5, 0.9, 0.7});  // grasp 0 (the best quality) unreachable
  const FakeCheck check({2, 3});                 // grasp 1 reachable but not executable
  PathUtilityConfig utility = oneYaw();
  utility.grasp_choice = GraspChoice::BestQualityReachable;
  const ExecUtility u = executablePathUtility(reach, check, ObservedWorld{}, grasps(4),
                                              {0.0, 0.0}, {1.0, 0.0}, 2.0, utility, {});
  EXPECT_EQ(check.asked, (std::vector<int>{1, 2}));
  EXPECT_EQ(u.best_grasp, 2);
  EXPECT_DOUBLE_EQ(u.j_exec, 0.9 / 2.0);
}

TEST(ExecutableUtility, NothingExecutableWithinTheBudgetIsZero) {
  const FakeReach reach({0.5, 0.9, 0.0, 0.7});
  const FakeCheck check({0});
  ExecCheckConfig cfg;
  cfg.max_checks_per_goal = 2;  // grasps 1 and 3 only; grasp 0 is never asked
  const ExecUtility u = executablePathUtility(reach, check, ObservedWorld{}, grasps(4),
                                              {0.0, 0.0}, {1.0, 0.0}, 2.0, oneYaw(), cfg);
  EXPECT_EQ(u.best_grasp, -1);
  EXPECT_EQ(u.j_exec, 0.0);
  EXPECT_EQ(check.asked, (std::vector<int>{1, 3}));
}

TEST(ExecutableUtility, UnreachableGraspsAreNeverChecked) {
  const FakeReach reach({0.0, 0.0});
  const FakeCheck check({0, 1});
  const ExecUtility u = executablePathUtility(reach, check, ObservedWorld{}, grasps(2),
                                              {0.0, 0.0}, {1.0, 0.0}, 2.0, oneYaw(), {});
  EXPECT_EQ(u.best_grasp, -1);
  EXPECT_TRUE(check.asked.empty());
}

}  // namespace
}  // namespace apm::core
