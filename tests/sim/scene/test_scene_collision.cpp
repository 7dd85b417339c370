#include <gtest/gtest.h>

#include "apm/sim/scene_collision.hpp"
#include "scene_test_util.hpp"

namespace {

using namespace apm::sim;

std::size_t indexOf(const Scene& s, const std::string& id) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].model_id == id) return i;
  return s.objects.size();
}

bool hasPair(const std::vector<CollisionPair>& pairs, CollisionPair::Kind kind, std::size_t a, std::size_t b) {
  for (const auto& p : pairs) {
    if (p.kind != kind) continue;
    const auto pa = static_cast<std::size_t>(p.a), pb = static_cast<std::size_t>(p.b);
    if ((pa == a && pb == b) || (kind == CollisionPair::Kind::ObjectObject && pa == b && pb == a)) return true;
  }
  return false;
}

TEST(SceneCollision, ReportsOverlappingObjects) {
  Scene s = test::scenesOf(SceneKind::Complex).front();
  ASSERT_TRUE(findCollisions(s).empty());
  const std::size_t mug = indexOf(s, "025_mug"), banana = indexOf(s, "011_banana");
  s.objects[banana].pose.position_m.head<2>() = s.objects[mug].pose.position_m.head<2>();
  const auto pairs = findCollisions(s);
  EXPECT_TRUE(hasPair(pairs, CollisionPair::Kind::ObjectObject, mug, banana));
  EXPECT_FALSE(describe(pairs.front(), s).empty());
}

TEST(SceneCollision, ReportsObjectsSunkIntoTheTable) {
  Scene s = test::scenesOf(SceneKind::Simple).front();
  s.objects[0].pose.position_m.z() -= 0.005;
  EXPECT_TRUE(hasPair(findCollisions(s), CollisionPair::Kind::ObjectTable, 0, 0));
  s.objects[0].pose.position_m.z() += 0.0052;  // 0.3 mm above the top: clear
  EXPECT_TRUE(findCollisions(s).empty());
}

TEST(SceneCollision, MugIsHollowForTheCheck) {
  // A tiny sphere-like object (a mesh cube) inside the mug's cup touches nothing; on its wall it does.
  ObjectCatalog catalog = makeYcbCatalog();
  ObjectModel cube;
  cube.id = "cube";
  cube.mass_kg = 0.01;
  cube.parts.push_back(ShapePart::box({0.02, 0.02, 0.02}, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.01))));
  catalog.add(cube);
  Scene s = test::scenesOf(SceneKind::Complex).front();
  const std::size_t mug = indexOf(s, "025_mug");
  SceneObject o{"cube", s.objects[mug].pose};
  o.pose.position_m.z() += 0.03;  // inside the cup, above its 6 mm bottom
  s.objects.push_back(o);
  const std::size_t cube_i = s.objects.size() - 1;
  EXPECT_FALSE(hasPair(findCollisions(s, catalog), CollisionPair::Kind::ObjectObject, mug, cube_i));
  s.objects.back().pose.position_m += s.objects[mug].pose.T_W_O().linear() * Eigen::Vector3d(0, 0.038, 0);
  EXPECT_TRUE(hasPair(findCollisions(s, catalog), CollisionPair::Kind::ObjectObject, mug, cube_i));
}

TEST(SceneCollision, ReportsObjectsInsideTheObstacle) {
  Scene s = test::scenesOf(SceneKind::Complex).front();
  ASSERT_EQ(s.obstacles.size(), 1u);
  s.objects[0].pose.position_m = Eigen::Vector3d(s.obstacles[0].center_xy_m.x(), s.obstacles[0].center_xy_m.y(), 0.1);
  EXPECT_TRUE(hasPair(findCollisions(s), CollisionPair::Kind::ObjectObstacle, 0, 0));
}

}  // namespace
