// An episode opened on the simulator and stepped by its owner, as the server does: the same
// episode as run(), step by step; a user's rough target; stop.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "apm/sim/scene_generator.hpp"
#include "episode_test_util.hpp"

namespace apm::experiments {
namespace {

sim::Scene sceneFor(const EpisodeSpec& spec) {
  sim::SceneGenConfig c = test::runner().config().scene;
  c.kind = spec.scene_kind;
  c.seed = spec.seed;
  return sim::generateScene(c);
}

EpisodeSpec simpleSpec() {
  EpisodeSpec spec;
  spec.policy = "actpermoma";
  spec.seed = 7;
  return spec;
}

TEST(EpisodeSession, SteppedByHandItIsTheEpisodeRunGives) {
  const EpisodeSpec spec = simpleSpec();
  const EpisodeResult whole = test::runner().run(spec);
  const auto session = test::runner().open(sceneFor(spec), spec);
  int steps = 0;
  core::StepSnapshot snap;
  while (session->step(&snap)) {
    ++steps;
    EXPECT_EQ(session->result().steps, steps);
    EXPECT_GT(snap.timings.total_ms, 0.0);
  }
  ASSERT_TRUE(session->finished());
  const EpisodeResult stepped = session->result();
  EXPECT_EQ(stepped.outcome, whole.outcome);
  EXPECT_EQ(stepped.detail, whole.detail);
  EXPECT_EQ(stepped.steps, whole.steps);
  EXPECT_EQ(stepped.base_distance_m, whole.base_distance_m);  // bit for bit
  EXPECT_EQ(stepped.attempts, whole.attempts);
  EXPECT_EQ(stepped.config_json, whole.config_json);
  EXPECT_FALSE(session->stoppedByUser());
}

TEST(EpisodeSession, StopEndsItBeforeTheNextStep) {
  const EpisodeSpec spec = simpleSpec();
  const auto session = test::runner().open(sceneFor(spec), spec);
  ASSERT_TRUE(session->step());
  session->stop();
  EXPECT_FALSE(session->step());
  EXPECT_TRUE(session->finished());
  EXPECT_TRUE(session->stoppedByUser());
  EXPECT_EQ(session->result().steps, 1);
  EXPECT_EQ(session->result().outcome, EpisodeOutcome::Abort);
  EXPECT_EQ(session->result().detail, "stopped after 1 steps");
}

TEST(EpisodeSession, AUserRoughTargetReplacesTheScenes) {
  const EpisodeSpec spec = simpleSpec();
  const sim::Scene scene = sceneFor(spec);
  core::Aabb picked = scene.target_rough_box;
  picked.min_m.x() += 0.02;
  picked.max_m.x() += 0.02;
  const auto session = test::runner().open(scene, spec, picked);
  EXPECT_EQ(session->roughTarget().min_m, picked.min_m);
  core::StepSnapshot snap;
  ASSERT_TRUE(session->step(&snap));
  // The robot starts 2 m from the picked box's centre (the scene's is 2 cm away from it).
  EXPECT_NEAR((snap.base_W.position() - picked.center().head<2>()).norm(), 2.0, 1e-9);
  EXPECT_GT(std::abs((snap.base_W.position() - scene.target_rough_box.center().head<2>()).norm() - 2.0),
            1e-4);

  core::Aabb inverted = picked;
  std::swap(inverted.min_m, inverted.max_m);
  EXPECT_THROW((void)test::runner().open(scene, spec, inverted), std::invalid_argument);
  core::Aabb nan = picked;
  nan.min_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)test::runner().open(scene, spec, nan), std::invalid_argument);
}

}  // namespace
}  // namespace apm::experiments
