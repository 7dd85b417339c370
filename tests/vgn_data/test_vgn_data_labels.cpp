// Labels are reproducible from the seed: a stored grasp, read back from its shard and judged
// again in the scene its (seed, index) regenerates, gets its label; the yaw rule is VGN's.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "../experiments/temp_dir.hpp"
#include "apm/experiments/vgn_data_run.hpp"
#include "apm/experiments/vgn_grasp_labelling.hpp"
#include "apm/experiments/vgn_scene_data.hpp"
#include "apm/experiments/vgn_shard.hpp"

namespace apm::experiments {
namespace {

VgnDataConfig smallConfig() {
  VgnDataConfig c;
  c.grasps_per_scene = 8;
  return c;
}

TEST(VgnDataLabels, StoredGraspsReJudgeToTheirLabels) {
  const VgnDataConfig config = smallConfig();
  sim::DepthRenderer renderer(config.camera);
  const test::TempDir dir;
  int positives = 0, negatives = 0;
  for (std::uint64_t k = 0; k < 2; ++k) {
    const VgnSceneKind kind = vgnKindOfScene(VgnKindChoice::Both, k);
    const VgnSceneData d = generateVgnScene(config, kind, 5, k, renderer);
    writeVgnShard(dir.path().string(), d, config);
    const VgnShard shard = readVgnShard(vgnShardNpzPath(dir.path().string(), k));
    // The scene comes back from the seed alone.
    const VgnSceneData again = generateVgnScene(config, d.kind, 5, k, renderer);
    ASSERT_EQ(again.workspace.scene, d.workspace.scene);
    ASSERT_EQ(shard.grasps.size(), d.grasps.size());
    for (const VgnGraspSample& g : shard.grasps) {
      EXPECT_EQ(judgeVgnGrasp(config, again.workspace, g), g.label);
      const bool any = std::any_of(g.yaw_success.begin(), g.yaw_success.end(),
                                   [](std::uint8_t s) { return s != 0; });
      EXPECT_EQ(any, g.label);
      EXPECT_EQ(g.yaw_success.size(), 6u);
      (g.label ? positives : negatives)++;
    }
  }
  EXPECT_EQ(positives + negatives, 16);
  EXPECT_GT(positives, 0);  // both labels are re-judged (seed 5 has some of each)
  EXPECT_GT(negatives, 0);
}

TEST(VgnDataLabels, WidestRunMiddleIsVgnsPeak) {
  using S = std::vector<std::uint8_t>;
  EXPECT_EQ(widestSuccessRunMiddle(S{0, 0, 0, 0, 0, 0}), -1);
  EXPECT_EQ(widestSuccessRunMiddle(S{1, 0, 0, 0, 0, 0}), 0);
  EXPECT_EQ(widestSuccessRunMiddle(S{0, 1, 1, 0, 0, 0}), 1);     // even run: rounded down
  EXPECT_EQ(widestSuccessRunMiddle(S{0, 1, 1, 1, 0, 0}), 2);
  EXPECT_EQ(widestSuccessRunMiddle(S{1, 0, 0, 1, 1, 1}), 4);     // the longer run wins
  EXPECT_EQ(widestSuccessRunMiddle(S{1, 1, 0, 0, 1, 1}), 0);     // ties: the first
  EXPECT_EQ(widestSuccessRunMiddle(S{1, 1, 1, 1, 1, 1}), 2);
}

}  // namespace
}  // namespace apm::experiments
