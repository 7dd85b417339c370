// Whole episodes in the internal simulator: a fixed scene ends in a grasp that lifts the target,
// a target walled off by obstacles aborts within the view budget, and the same spec gives the
// same episode.
#include <gtest/gtest.h>

#include <numbers>

#include "apm/sim/scene_generator.hpp"
#include "episode_test_util.hpp"

namespace apm::experiments {
namespace {

using test::runner;

EpisodeSpec spec(const std::string& policy, sim::SceneKind kind, std::uint64_t seed) {
  EpisodeSpec s;
  s.policy = policy;
  s.scene_kind = kind;
  s.seed = seed;
  return s;
}

// Everything but the wall-clock fields.
void expectSameEpisode(const EpisodeResult& a, const EpisodeResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.detail, b.detail);
  EXPECT_EQ(a.views, b.views);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.base_distance_m, b.base_distance_m);
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_EQ(a.config_json, b.config_json);
}

TEST(Episode, ActPerMoMaGraspsTheTargetInASimpleScene) {
  EpisodeLog log;
  const EpisodeResult r = runner().run(spec("actpermoma", sim::SceneKind::Simple, 7), &log);
  EXPECT_EQ(r.outcome, EpisodeOutcome::Success) << toString(r.outcome) << ": " << r.detail;
  ASSERT_EQ(r.graspAttempts(), 1);
  EXPECT_EQ(r.attempts[0].reference, EpisodeOutcome::Success) << r.attempts[0].reference_detail;
  EXPECT_EQ(r.attempts[0].step, r.steps - 1);
  EXPECT_GE(r.views, 2);
  EXPECT_LE(r.views, resolvedSetup(r.spec).max_views);
  EXPECT_GT(r.base_distance_m, 0.0);
  EXPECT_GT(r.lastGraspQuality(), 0.0);
  ASSERT_EQ(log.steps.size(), static_cast<std::size_t>(r.steps));
  EXPECT_EQ(log.steps.back().decision.kind, core::DecisionKind::Grasp);
  for (std::size_t i = 0; i < log.steps.size(); ++i)
    EXPECT_EQ(log.steps[i].step_index, static_cast<int>(i));
}

TEST(Episode, SameSpecSameEpisode) {
  for (const char* policy : {"actpermoma", "random"}) {
    const EpisodeSpec s = spec(policy, sim::SceneKind::Complex, 5);
    expectSameEpisode(runner().run(s), runner().run(s));
  }
}

// The table ringed by tall boxes: no base goal can be reached, so no view helps and no grasp is
// ever within the arm's reach; the episode must end in Abort within the budget.
TEST(Episode, WalledOffTargetAbortsWithinBudget) {
  sim::SceneGenConfig cfg;
  cfg.kind = sim::SceneKind::Simple;
  cfg.seed = 2;
  sim::Scene scene = sim::generateScene(cfg);
  scene.obstacles.clear();
  const Eigen::Vector2d c = scene.table.center_xy_m;
  for (int k = 0; k < 4; ++k) {
    const double a = scene.table.yaw_rad + k * std::numbers::pi / 2.0;
    sim::FloorObstacle wall;
    wall.center_xy_m = c + 0.75 * Eigen::Vector2d(std::cos(a), std::sin(a));
    wall.yaw_rad = a;
    wall.size_m = {0.2, 1.7, 1.6};
    scene.obstacles.push_back(wall);
  }
  const EpisodeResult r = runner().runScene(scene, spec("actpermoma", cfg.kind, cfg.seed));
  EXPECT_EQ(r.outcome, EpisodeOutcome::Abort) << r.detail;
  EXPECT_EQ(r.graspAttempts(), 0);
  EXPECT_LE(r.views, resolvedSetup(r.spec).max_views);
}

TEST(Episode, UnknownPolicyAndBadOverridesAreErrors) {
  EXPECT_THROW((void)runner().run(spec("greedy", sim::SceneKind::Simple, 1)),
               std::invalid_argument);
  EpisodeSpec s = spec("naive", sim::SceneKind::Simple, 1);
  s.overrides.ig_weight = 3.0;  // Naive has no IG term
  EXPECT_THROW((void)runner().run(s), std::invalid_argument);
  s = spec("actpermoma", sim::SceneKind::Simple, 1);
  s.overrides.quality_threshold = 1.5;
  EXPECT_THROW((void)runner().run(s), std::invalid_argument);
}

}  // namespace
}  // namespace apm::experiments
