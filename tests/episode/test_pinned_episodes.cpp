// A handful of episodes pinned to what they did when the committed results were made (with the
// tests' quick reachability map): a refactor that changes what episodes do fails here instead of
// silently changing the tables. When a change is meant to alter behaviour, rerun the results and
// update these pins in the same commit.
#include <gtest/gtest.h>

#include "episode_test_util.hpp"

namespace apm::experiments {
namespace {

using test::runner;

struct Pin {
  const char* policy;
  sim::SceneKind kind;
  std::uint64_t seed;
  SuccessCriterion criterion;
  EpisodeOutcome outcome;
  int steps;
  double base_distance_m;
  int attempts;
};

// Distances are bit-for-bit reproducible on one build; the tolerance only allows for another
// compiler's floating-point contraction.
constexpr double kDistanceTolerance_m = 1e-9;

TEST(PinnedEpisodes, SpecsGiveTheRecordedOutcomesStepsAndDistances) {
  using enum sim::SceneKind;
  using enum SuccessCriterion;
  using O = EpisodeOutcome;
  const Pin pins[] = {
      {"actpermoma", Simple, 2, Reference, O::Success, 11, 2.6820537903642601, 1},
      {"actpermoma", Complex, 3, Physical, O::Slipped, 30, 7.4222041231599123, 3},
      {"actpermoma", Complex, 3, Reference, O::Success, 12, 2.8400389806833219, 1},
      {"random", Simple, 7, Physical, O::Success, 9, 2.3191064459232584, 1},
      {"breyer", Complex, 5, Reference, O::Success, 7, 1.7510358667964687, 1},
      {"naive", Simple, 1, Reference, O::Success, 5, 1.1805573440611423, 1},
  };
  for (const Pin& p : pins) {
    EpisodeSpec spec;
    spec.policy = p.policy;
    spec.scene_kind = p.kind;
    spec.seed = p.seed;
    spec.criterion = p.criterion;
    const EpisodeResult r = runner().run(spec);
    const std::string what = cellLabel(spec) + " " + sim::sceneKindName(p.kind) + " seed " +
                             std::to_string(p.seed) + ": " + r.detail;
    EXPECT_EQ(r.outcome, p.outcome) << what;
    EXPECT_EQ(r.steps, p.steps) << what;
    EXPECT_EQ(r.views, p.steps) << what;  // one view per step
    EXPECT_NEAR(r.base_distance_m, p.base_distance_m, kDistanceTolerance_m) << what;
    EXPECT_EQ(r.graspAttempts(), p.attempts) << what;
  }
}

// As the reference: a grasp that fails (here the arm's approach collides) makes the policy forget
// the target and the base back off; a later attempt succeeds within the same view budget.
TEST(EpisodeRetries, AFailedGraspIsFollowedByARetryThatSucceeds) {
  EpisodeSpec spec;
  spec.policy = "random";
  spec.scene_kind = sim::SceneKind::Simple;
  spec.seed = 13;
  spec.criterion = SuccessCriterion::Physical;
  EpisodeLog log;
  const EpisodeResult r = runner().run(spec, &log);
  ASSERT_EQ(r.graspAttempts(), 2) << r.detail;
  const GraspAttempt& failed = r.attempts[0];
  const GraspAttempt& retried = r.attempts[1];
  EXPECT_EQ(failed.physical, EpisodeOutcome::Collided) << failed.physical_detail;
  EXPECT_EQ(retried.physical, EpisodeOutcome::Success) << retried.physical_detail;
  EXPECT_EQ(r.outcome, EpisodeOutcome::Success);
  EXPECT_LT(failed.step, retried.step);
  // Both are scored by the other criterion too: the reference one calls the first a success.
  EXPECT_EQ(failed.reference, EpisodeOutcome::Success) << failed.reference_detail;

  // After the failure the base backed off (0.5 m away from the target) before the next view, and
  // the policy forgot the target: its azimuth coverage starts again from that one view, so it
  // explores before grasping again.
  const auto& at_grasp = log.steps[static_cast<std::size_t>(failed.step)];
  const auto& after = log.steps[static_cast<std::size_t>(failed.step) + 1];
  EXPECT_GT(at_grasp.covered_azimuth_rad, 0.5);
  EXPECT_EQ(after.covered_azimuth_rad, 0.0);
  EXPECT_EQ(after.mode, core::GoalMode::Explore);
  EXPECT_GT((after.base_W.position() - at_grasp.base_W.position()).norm(), 0.4);
  EXPECT_NE(r.detail.find("success"), std::string::npos) << r.detail;
}

// The same episode decided by the reference criterion ends at the first attempt, which that
// criterion calls a success.
TEST(EpisodeRetries, TheDecidingCriterionChoosesWhetherToRetry) {
  EpisodeSpec spec;
  spec.policy = "random";
  spec.scene_kind = sim::SceneKind::Simple;
  spec.seed = 13;
  const EpisodeResult r = runner().run(spec);
  ASSERT_EQ(r.graspAttempts(), 1) << r.detail;
  EXPECT_EQ(r.outcome, EpisodeOutcome::Success);
  EXPECT_EQ(r.attempts[0].physical, EpisodeOutcome::Collided);
}

}  // namespace
}  // namespace apm::experiments
