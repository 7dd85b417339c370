// The first view, public for previews: exactly where an episode takes its first picture (the
// runner starts from it), for the runner's start distance and a user's rough target too; the
// base stands the start distance from the rough target, facing it, and the camera looks at it;
// a bad config or rough target is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>

#include "apm/experiments/first_view.hpp"
#include "apm/sim/scene_generator.hpp"
#include "episode_test_util.hpp"

namespace apm::experiments {
namespace {

sim::Scene sceneOf(sim::SceneKind kind, std::uint64_t seed) {
  sim::SceneGenConfig c = EpisodeRunnerConfig{}.scene;
  c.kind = kind;
  c.seed = seed;
  return sim::generateScene(c);
}

// The first step's snapshot of an episode of `config` on `scene` (no reachability map: the
// first view does not depend on it).
core::StepSnapshot firstStep(const EpisodeRunnerConfig& config, const sim::Scene& scene,
                             const core::Aabb& rough_W) {
  const EpisodeRunner runner(test::model(), nullptr, config);
  EpisodeSpec spec;
  spec.policy = "naive";
  spec.seed = 5;
  const auto session = runner.open(scene, spec, rough_W);
  core::StepSnapshot first;
  EXPECT_TRUE(session->step(&first));
  return first;
}

TEST(FirstView, IsWhereTheEpisodeTakesItsFirstPictureBitForBit) {
  EpisodeRunnerConfig far;
  far.start_distance_m = 2.7;
  for (const auto& [kind, seed] : {std::pair{sim::SceneKind::Simple, 2u}, std::pair{sim::SceneKind::ComplexOccluded, 6u}})
    for (const EpisodeRunnerConfig& config : {EpisodeRunnerConfig{}, far}) {
      const sim::Scene scene = sceneOf(kind, seed);
      core::Aabb picked = scene.target_rough_box;  // a user's pick, 3 cm off the scene's
      picked.min_m.y() += 0.03;
      picked.max_m.y() += 0.03;
      for (const core::Aabb& rough : {scene.target_rough_box, picked}) {
        const FirstView view = firstView(*test::model(), scene, rough, config);
        const core::StepSnapshot first = firstStep(config, scene, rough);
        EXPECT_EQ(view.T_W_C.matrix(), first.T_W_C.matrix()) << "seed " << seed;
        EXPECT_EQ(view.head.base.x_m, first.base_W.x_m);
        EXPECT_EQ(view.head.base.y_m, first.base_W.y_m);
        EXPECT_EQ(view.head.base.yaw_rad, first.base_W.yaw_rad);
      }
    }
}

TEST(FirstView, StandsTheStartDistanceFromTheRoughTargetFacingAndLookingAtIt) {
  EpisodeRunnerConfig config;
  config.start_distance_m = 1.6;
  const sim::Scene scene = sceneOf(sim::SceneKind::Complex, 3);
  const Eigen::Vector3d target = scene.target_rough_box.center();
  const FirstView view = firstView(*test::model(), scene, scene.target_rough_box, config);
  const Eigen::Vector2d to_target = target.head<2>() - view.head.base.position();
  EXPECT_NEAR(to_target.norm(), 1.6, 1e-12);
  EXPECT_NEAR(std::remainder(std::atan2(to_target.y(), to_target.x()) - view.head.base.yaw_rad, 2 * std::numbers::pi), 0.0, 1e-12);
  // The camera's optical axis (z) points at the target's centre, and its eye is the model's.
  const Eigen::Vector3d eye = view.T_W_C.translation();
  const double off_rad = std::acos(std::clamp(view.T_W_C.linear().col(2).dot((target - eye).normalized()), -1.0, 1.0));
  EXPECT_LT(off_rad, 0.01);
  const Eigen::Isometry3d T = test::model()->T_W_C(view.head.base, view.head.torso_m, view.head.pan_rad, view.head.tilt_rad);
  EXPECT_EQ(T.matrix(), view.T_W_C.matrix());
}

TEST(FirstView, ABadConfigOrRoughTargetIsRefused) {
  const sim::Scene scene = sceneOf(sim::SceneKind::Simple, 2);
  EpisodeRunnerConfig close;
  close.start_distance_m = 0.1;
  EXPECT_THROW((void)firstView(*test::model(), scene, scene.target_rough_box, close), std::invalid_argument);
  core::Aabb inverted = scene.target_rough_box;
  std::swap(inverted.min_m, inverted.max_m);
  EXPECT_THROW((void)firstView(*test::model(), scene, inverted), std::invalid_argument);
  core::Aabb nan = scene.target_rough_box;
  nan.max_m.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)firstView(*test::model(), scene, nan), std::invalid_argument);
}

}  // namespace
}  // namespace apm::experiments
