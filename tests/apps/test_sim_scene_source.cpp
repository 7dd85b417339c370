#include <gtest/gtest.h>

#include "apm/app/sim_scene_source.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

TEST(SimSceneSource, KindsAndDeterministicScenesInTheSceneFormat) {
  const SimSceneSource source;
  EXPECT_EQ(source.kinds(), (std::vector<std::string>{"simple", "complex", "complex_hard", "complex_occluded"}));
  const nlohmann::json a = source.generate("complex", 7);
  EXPECT_EQ(a, source.generate("complex", 7));
  EXPECT_NE(a, source.generate("complex", 8));
  const sim::Scene scene = sim::sceneFromJson(a);  // loads back: the scene file format
  EXPECT_EQ(scene.kind, sim::SceneKind::Complex);
  EXPECT_EQ(scene.seed, 7U);
  EXPECT_GE(scene.target_index, 0);
  EXPECT_THROW((void)source.generate("kitchen", 1), std::invalid_argument);
}

}  // namespace
}  // namespace apm::app
