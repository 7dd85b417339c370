// One scene of the protocol: determined by (seed, index), objects settled inside the workspace,
// the grid in VGN's convention.
#include <cmath>

#include <gtest/gtest.h>

#include "apm/core/random.hpp"
#include "apm/core/vgn_grid.hpp"
#include "apm/experiments/vgn_observation.hpp"
#include "apm/experiments/vgn_scene_data.hpp"
#include "apm/experiments/vgn_workspace_scene.hpp"
#include "apm/sim/scene_collision.hpp"
#include "apm/sim/scene_settle.hpp"

namespace apm::experiments {
namespace {

bool sameGrasps(const std::vector<VgnGraspSample>& a, const std::vector<VgnGraspSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].pos_voxel != b[i].pos_voxel || a[i].quat_wxyz != b[i].quat_wxyz ||
        a[i].width_m != b[i].width_m || a[i].label != b[i].label ||
        a[i].yaw_success != b[i].yaw_success || a[i].target_object != b[i].target_object)
      return false;
  return true;
}

TEST(VgnDataScene, SameSeedAndIndexGiveTheSameScene) {
  VgnDataConfig config;
  config.grasps_per_scene = 4;
  sim::DepthRenderer renderer(config.camera);
  const VgnSceneData a = generateVgnScene(config, VgnSceneKind::Pile, 3, 1, renderer);
  const VgnSceneData b = generateVgnScene(config, VgnSceneKind::Pile, 3, 1, renderer);
  EXPECT_EQ(a.workspace.scene, b.workspace.scene);
  EXPECT_EQ(a.grid, b.grid);
  EXPECT_TRUE(sameGrasps(a.grasps, b.grasps));
  const VgnSceneData other = generateVgnScene(config, VgnSceneKind::Pile, 3, 2, renderer);
  EXPECT_NE(other.scene_seed, a.scene_seed);
  EXPECT_FALSE(other.workspace.scene == a.workspace.scene);
  EXPECT_NE(vgnSceneSeed(4, 1), a.scene_seed);
}

void expectSettledInside(const VgnWorkspaceScene& ws, const VgnDataConfig& c) {
  ASSERT_FALSE(ws.scene.objects.empty());
  EXPECT_LE(static_cast<int>(ws.scene.objects.size()), ws.objects_drawn);
  for (std::size_t i = 0; i < ws.scene.objects.size(); ++i) {
    const Eigen::Vector3d p = ws.scene.objects[i].pose.position_m - ws.origin_W;
    EXPECT_TRUE((p.array() >= 0.0).all() && (p.array() <= c.workspace_size_m).all()) << i;
    // Resting on the table or on other objects: nothing below the top, nothing floating high.
    const core::Aabb box = sim::objectWorldAabb(ws.scene, i);
    EXPECT_GT(box.min_m.z(), c.table_height_m - 0.002) << i;
    EXPECT_LT(box.min_m.z(), c.table_height_m + 0.15) << i;
  }
}

TEST(VgnDataScene, PilesAndPackedScenesSettleInsideTheWorkspace) {
  const VgnDataConfig config;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    core::Rng pile_rng(seed), packed_rng(seed);
    const VgnWorkspaceScene pile = makeVgnWorkspaceScene(config, VgnSceneKind::Pile, pile_rng);
    expectSettledInside(pile, config);
    const VgnWorkspaceScene packed =
        makeVgnWorkspaceScene(config, VgnSceneKind::Packed, packed_rng);
    expectSettledInside(packed, config);
    // Packed objects stand upright and apart (on the table: settled, they touch its top).
    for (const sim::CollisionPair& pair : sim::findCollisions(packed.scene))
      EXPECT_NE(pair.kind, sim::CollisionPair::Kind::ObjectObject) << describe(pair, packed.scene);
    for (const sim::SceneObject& o : packed.scene.objects)
      EXPECT_GT((o.pose.orientation * Eigen::Vector3d::UnitZ()).z(), 0.99) << o.model_id;
  }
}

TEST(VgnDataScene, SettleDropsAnObjectOntoTheTable) {
  sim::Scene scene = emptyVgnWorkspace(VgnDataConfig{}).scene;
  sim::SceneObject box;
  box.model_id = "004_sugar_box";
  box.pose.position_m = Eigen::Vector3d(0.0, 0.0, scene.table.height_m + 0.05);
  scene.objects.push_back(box);
  const sim::SettleResult r = sim::settleObjects(scene, {});
  EXPECT_TRUE(r.rested);
  EXPECT_NEAR(r.scene.objects[0].pose.position_m.z(), scene.table.height_m, 0.003);
  sim::SettleConfig bad;
  bad.rest_speed_mps = 0.0;
  EXPECT_THROW((void)sim::settleObjects(scene, {}, bad), std::invalid_argument);
}

TEST(VgnDataScene, GridFollowsVgnsConvention) {
  core::TsdfVolumeConfig c;
  c.resolution = 2;
  core::TsdfVolume v(c);
  // Unobserved, far inside, the -0.98 edge (kept), mid, zero, just under 0.98, 0.98, far outside.
  v.setData({0.5f, -1.0f, -0.98f, -0.5f, 0.0f, 0.97f, 0.98f, 1.0f},
            {0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f});
  const std::vector<float> g = core::vgnGrid(v);
  const std::vector<float> expected{0.0f, 0.0f, 0.01f, 0.25f, 0.5f, 0.985f, 0.0f, 0.0f};
  ASSERT_EQ(g.size(), expected.size());
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(g[i], expected[i], 1e-6) << i;
}

TEST(VgnDataScene, ObservedGridIsInUnitRangeAndZeroWhereUnobserved) {
  const VgnDataConfig config;
  core::Rng rng(9);
  const VgnWorkspaceScene ws = makeVgnWorkspaceScene(config, VgnSceneKind::Packed, rng);
  sim::DepthRenderer renderer(config.camera);
  const VgnObservation obs = observeVgnScene(config, ws, drawVgnViews(config, ws.origin_W, rng),
                                             renderer);
  const std::vector<float> g = core::vgnGrid(obs.grid);
  ASSERT_EQ(g.size(), 40u * 40u * 40u);
  std::size_t nonzero = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        const float value = g[obs.grid.index(i, j, k)];
        EXPECT_GE(value, 0.0f);
        EXPECT_LE(value, 1.0f);
        if (!obs.grid.observed(i, j, k)) {
          EXPECT_EQ(value, 0.0f);
        }
        nonzero += value > 0.0f;
      }
  EXPECT_GT(nonzero, 1000u);
  // The table top at 0.05 m in the workspace: the value crosses 0.5 between voxels 6 and 7
  // (centres at 0.04875 and 0.05625 m) above a bare corner of the table.
  EXPECT_LT(g[obs.grid.index(2, 2, 6)], 0.5f);
  EXPECT_GT(g[obs.grid.index(2, 2, 7)], 0.5f);
}

}  // namespace
}  // namespace apm::experiments
