// A user's pick (a drawn box or a clicked point) selects the same object wherever it is read:
// the episode backend and the step renderer share this rule.
#include <gtest/gtest.h>

#include "../../apps/src/user_target.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::app {
namespace {

sim::Scene complexScene() {
  sim::SceneGenConfig c;
  c.kind = sim::SceneKind::Complex;
  c.seed = 7;
  return sim::generateScene(c);
}

TEST(UserTarget, APointOrABoxOnAnObjectPicksItAndAPointOnNothingPicksNone) {
  const sim::Scene scene = complexScene();
  const sim::SceneGenConfig gen;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::Aabb b = sim::objectWorldAabb(scene, i);
    const Eigen::Vector3d c = b.center();
    const auto by_point = pickTarget(scene, {{"point_m", {c.x(), c.y(), c.z()}}}, gen);
    EXPECT_EQ(by_point.object, static_cast<int>(i));
    EXPECT_TRUE(by_point.rough_box_W.contains(c));
    const nlohmann::json box{{"min_m", {b.min_m.x(), b.min_m.y(), b.min_m.z()}},
                             {"max_m", {b.max_m.x(), b.max_m.y(), b.max_m.z()}}};
    const auto by_box = pickTarget(scene, box, gen);
    EXPECT_EQ(by_box.object, static_cast<int>(i));
    EXPECT_EQ(by_box.rough_box_W.min_m, b.min_m);  // a drawn box is kept as drawn
  }
  EXPECT_EQ(pickTarget(scene, {{"point_m", {50.0, 50.0, 0.5}}}, gen).object, -1);
  EXPECT_THROW((void)pickTarget(scene, {{"centre", {0, 0, 0}}}, gen), std::invalid_argument);
  EXPECT_THROW((void)pickTarget(scene, {{"point_m", {0, 0}}}, gen), std::invalid_argument);
}

}  // namespace
}  // namespace apm::app
