#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "apm/sim/scene_collision.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"
#include "scene_test_util.hpp"

namespace {

using namespace apm::sim;
using apm::sim::test::scenesOf;

constexpr SceneKind kKinds[] = {SceneKind::Simple, SceneKind::Complex, SceneKind::ComplexHard,
                                SceneKind::ComplexOccluded};

// Rectangle corners in the floor plane.
std::vector<Eigen::Vector2d> corners(const Eigen::Vector2d& c, double yaw, const Eigen::Vector2d& size) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  std::vector<Eigen::Vector2d> out;
  for (const double sx : {-0.5, 0.5})
    for (const double sy : {-0.5, 0.5}) out.push_back(c + R * Eigen::Vector2d(sx * size.x(), sy * size.y()));
  return out;
}

// Separating-axis test for two rectangles, with a required gap.
bool separated(const std::vector<Eigen::Vector2d>& a, double yaw_a, const std::vector<Eigen::Vector2d>& b,
               double yaw_b, double gap) {
  for (const double yaw : {yaw_a, yaw_b})
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = Eigen::Rotation2Dd(yaw).toRotationMatrix().col(k);
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a) { amin = std::min(amin, axis.dot(p)); amax = std::max(amax, axis.dot(p)); }
      for (const auto& p : b) { bmin = std::min(bmin, axis.dot(p)); bmax = std::max(bmax, axis.dot(p)); }
      if (amax + gap <= bmin || bmax + gap <= amin) return true;
    }
  return false;
}

double pointRectDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw, const Eigen::Vector2d& size) {
  const Eigen::Vector2d q = Eigen::Rotation2Dd(-yaw).toRotationMatrix() * (p - c);
  return (q.cwiseAbs() - 0.5 * size).cwiseMax(0.0).norm();
}

// Closed boxes, as the reference's overlap test treats them: touching counts as overlapping.
bool overlap(const apm::core::Aabb& a, const apm::core::Aabb& b) {
  return (a.min_m.array() <= b.max_m.array()).all() && (b.min_m.array() <= a.max_m.array()).all();
}

apm::core::Aabb tableFrameAabb(const Scene& s, std::size_t i) {
  return modelAabb(ycbCatalog().at(s.objects[i].model_id),
                   s.table.T_W_T().inverse() * s.objects[i].pose.T_W_O());
}

TEST(SceneGenerator, ReferenceTableAtTwoMetresFacingTheRobot) {
  for (const SceneKind kind : kKinds)
    for (const Scene& s : scenesOf(kind)) {
      EXPECT_EQ(s.table.height_m, 0.50);
      EXPECT_EQ(s.table.top_size_m, Eigen::Vector2d(0.55, 0.77));  // the long side faces the robot
      EXPECT_NEAR(s.table.center_xy_m.norm(), 2.0, 1e-12);
      EXPECT_EQ(s.robot_start.position(), Eigen::Vector2d::Zero());
      const double bearing = std::atan2(s.table.center_xy_m.y(), s.table.center_xy_m.x());
      EXPECT_NEAR(apm::core::wrapAngle(s.robot_start.yaw_rad - bearing), 0.0, 1e-12);  // facing the table
      EXPECT_NEAR(apm::core::wrapAngle(s.table.yaw_rad - bearing), 0.0, 1e-12);  // its x away from the robot
    }
}

TEST(SceneGenerator, ObjectsStandUprightOnTheTopInsideTheSquare) {
  const SceneGenConfig defaults;
  for (const SceneKind kind : kKinds) {
    const double half = 0.5 * (kind == SceneKind::Simple ? defaults.simple_square_m : defaults.complex_square_m);
    const auto& ids = kind == SceneKind::Simple ? defaults.simple_object_ids : defaults.complex_object_ids;
    for (const Scene& s : scenesOf(kind)) {
      ASSERT_EQ(s.objects.size(), ids.size());
      for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(s.objects[i].model_id, ids[i]);
      const Eigen::Isometry3d T_T_W = s.table.T_W_T().inverse();
      const Eigen::Vector2d top_half = 0.5 * s.table.top_size_m;
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const std::string what = std::string(sceneKindName(kind)) + " seed " + std::to_string(s.seed) + " " + ids[i];
        const auto b = objectWorldAabb(s, i);
        EXPECT_GE(b.min_m.z(), s.table.height_m) << what;
        EXPECT_LE(b.min_m.z(), s.table.height_m + 1e-3) << what;
        const Eigen::Vector3d c_T = T_T_W * b.center();
        EXPECT_LE(std::abs(c_T.x()), half + 1e-9) << what;
        EXPECT_LE(std::abs(c_T.y()), half + 1e-9) << what;
        const auto f = tableFrameAabb(s, i);  // the footprint on the top
        EXPECT_TRUE((f.min_m.head<2>().array() >= -top_half.array()).all() &&
                    (f.max_m.head<2>().array() <= top_half.array()).all()) << what;
        const auto& q = s.objects[i].pose.orientation;
        EXPECT_NEAR(q.norm(), 1.0, 1e-12);
        const Eigen::Vector3d z_W = q.toRotationMatrix().col(2);
        EXPECT_NEAR(z_W.z(), 1.0, 1e-9) << what << ": not upright";
        EXPECT_NEAR(z_W.head<2>().norm(), 0.0, 1e-9) << what << ": not upright";
      }
    }
  }
}

TEST(SceneGenerator, TableFrameBoxesOfObjectsStandApart) {
  for (const SceneKind kind : kKinds)
    for (const Scene& s : scenesOf(kind)) {
      for (const auto& p : findCollisions(s)) ADD_FAILURE() << sceneKindName(kind) << " seed " << s.seed << ": " << describe(p, s);
      for (std::size_t i = 0; i < s.objects.size(); ++i)
        for (std::size_t j = i + 1; j < s.objects.size(); ++j)
          EXPECT_FALSE(overlap(tableFrameAabb(s, i), tableFrameAabb(s, j)))
              << sceneKindName(kind) << " seed " << s.seed << ": " << s.objects[i].model_id << " and "
              << s.objects[j].model_id;
    }
}

TEST(SceneGenerator, YawsAndBearingsCoverTheCircle) {
  double min_b = 10, max_b = -10, min_yaw = 10, max_yaw = -10;
  for (const Scene& s : scenesOf(SceneKind::Simple)) {
    min_b = std::min(min_b, s.robot_start.yaw_rad);
    max_b = std::max(max_b, s.robot_start.yaw_rad);
    EXPECT_GE(s.robot_start.yaw_rad, -std::numbers::pi);
    EXPECT_LT(s.robot_start.yaw_rad, std::numbers::pi);
    for (const auto& o : s.objects) {  // yaw relative to the table
      const Eigen::Vector3d x_W = o.pose.orientation.toRotationMatrix().col(0);
      const double yaw = apm::core::wrapAngle(std::atan2(x_W.y(), x_W.x()) - s.table.yaw_rad);
      min_yaw = std::min(min_yaw, yaw);
      max_yaw = std::max(max_yaw, yaw);
    }
  }
  EXPECT_LT(min_b, -3.0);
  EXPECT_GT(max_b, 3.0);
  EXPECT_LT(min_yaw, -3.0);
  EXPECT_GT(max_yaw, 3.0);
}

TEST(SceneGenerator, TargetIsTheFarthestOfAllButTheLastTwo) {
  for (const SceneKind kind : kKinds)
    for (const Scene& s : scenesOf(kind)) {
      const std::size_t candidates = s.objects.size() - 2;
      int expected = -1;
      double farthest = -1.0;
      for (std::size_t i = 0; i < candidates; ++i)
        if (const double d = distanceFromStartXY(s, i); d > farthest) {
          farthest = d;
          expected = static_cast<int>(i);
        }
      EXPECT_EQ(s.target_index, expected) << sceneKindName(kind) << " seed " << s.seed;
    }
}

TEST(SceneGenerator, RoughBoxIsTheTargetBoxWithTheReferenceMarginsShiftedUpToFourCentimetres) {
  double max_shift = 0.0;
  std::set<double> shifts;
  for (const SceneKind kind : kKinds)
    for (const Scene& s : scenesOf(kind)) {
      const auto tb = targetAabb(s);
      const auto& rb = s.target_rough_box;
      const std::string what = std::string(sceneKindName(kind)) + " seed " + std::to_string(s.seed);
      EXPECT_LT((rb.size() - (tb.size() + Eigen::Vector3d(0.08, 0.08, 0.10))).cwiseAbs().maxCoeff(), 1e-12) << what;
      EXPECT_EQ(rb.min_m.z(), tb.min_m.z()) << what;  // the bottom is the target's
      const Eigen::Vector2d shift = (rb.center() - tb.center()).head<2>();
      EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.04 + 1e-12) << what;
      EXPECT_TRUE(rb.contains(tb.min_m) && rb.contains(tb.max_m)) << what;
      max_shift = std::max(max_shift, shift.cwiseAbs().maxCoeff());
      shifts.insert(shift.x());
    }
  EXPECT_GT(max_shift, 0.035);  // the offsets span the reference's +-4 cm
  EXPECT_GT(shifts.size(), 500u);
}

TEST(SceneGenerator, ObstacleNearTheTableBearingAndClear) {
  const SceneGenConfig cfg;
  for (const SceneKind kind : kKinds)
    for (const Scene& s : scenesOf(kind)) {
      if (kind == SceneKind::Simple) {
        EXPECT_TRUE(s.obstacles.empty());
        continue;
      }
      ASSERT_EQ(s.obstacles.size(), 1u);
      const FloorObstacle& o = s.obstacles[0];
      const double bearing_table = std::atan2(s.table.center_xy_m.y(), s.table.center_xy_m.x());
      const double bearing_obst = std::atan2(o.center_xy_m.y(), o.center_xy_m.x());
      EXPECT_LE(std::abs(apm::core::wrapAngle(bearing_obst - bearing_table)), std::numbers::pi / 3 + 1e-12);
      EXPECT_LT(o.center_xy_m.norm(), 2.0);  // between robot and table
      for (int k = 0; k < 2; ++k) {
        EXPECT_GE(o.size_m[k], 0.3);
        EXPECT_LE(o.size_m[k], 0.6);
      }
      EXPECT_GE(o.size_m.z(), 0.4);
      EXPECT_LE(o.size_m.z(), 1.0);
      EXPECT_TRUE(separated(corners(o.center_xy_m, o.yaw_rad, o.size_m.head<2>()), o.yaw_rad,
                            corners(s.table.center_xy_m, s.table.yaw_rad, s.table.top_size_m), s.table.yaw_rad,
                            cfg.obstacle_table_clearance_m - 1e-9))
          << "seed " << s.seed;
      EXPECT_GE(pointRectDistance(Eigen::Vector2d::Zero(), o.center_xy_m, o.yaw_rad, o.size_m.head<2>()),
                0.27 + cfg.obstacle_robot_clearance_m - 1e-9);
      // At least two table sides stay approachable.
      int free_sides = 0;
      for (int k = 0; k < 4; ++k) {
        const double a = s.table.yaw_rad + k * std::numbers::pi / 2;
        const double half = 0.5 * (k % 2 == 0 ? s.table.top_size_m.x() : s.table.top_size_m.y());
        const Eigen::Vector2d p = s.table.center_xy_m + (half + 0.35) * Eigen::Vector2d(std::cos(a), std::sin(a));
        if (pointRectDistance(p, o.center_xy_m, o.yaw_rad, o.size_m.head<2>()) >= 0.37) ++free_sides;
      }
      EXPECT_GE(free_sides, 2);
      // The obstacle box is in the obstacle list, after the table's five boxes.
      const auto boxes = obstacleBoxes(s);
      ASSERT_EQ(boxes.size(), 6u);
      EXPECT_NEAR(boxes[5].T_W_B.translation().z(), 0.5 * o.size_m.z(), 1e-12);
    }
}

// The hard cell's scenes are the complex ones: the hardness is the episode's grasp rule.
TEST(SceneGenerator, HardScenesAreTheComplexScenesOfTheSameSeed) {
  for (const std::uint64_t seed : {0u, 7u, 1000u}) {
    SceneGenConfig cfg;
    cfg.seed = seed;
    cfg.kind = SceneKind::Complex;
    Scene complex = generateScene(cfg);
    cfg.kind = SceneKind::ComplexHard;
    const Scene hard = generateScene(cfg);
    EXPECT_EQ(hard.kind, SceneKind::ComplexHard);
    complex.kind = SceneKind::ComplexHard;
    EXPECT_EQ(hard, complex) << "seed " << seed;
  }
}

TEST(SceneGenerator, OccludedTargetIsFarAndOccludedByATallerObject) {
  const SceneGenConfig cfg;
  for (const Scene& s : scenesOf(SceneKind::ComplexOccluded)) {
    const auto ti = static_cast<std::size_t>(s.target_index);
    const auto tb = targetAabb(s);
    const double dt = distanceFromStartXY(s, ti);
    const Eigen::Vector3d c_T = s.table.T_W_T().inverse() * tb.center();
    EXPECT_GE(c_T.x(), 0.5 * cfg.complex_square_m - cfg.hard_far_band_m - 1e-9);  // far side
    const Eigen::Vector2d a = s.robot_start.position(), b = tb.center().head<2>();
    int taller = 0;
    bool blocked = false;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      if (i == ti) continue;
      const auto oi = objectWorldAabb(s, i);
      if (!(oi.size().z() > tb.size().z())) continue;
      ++taller;
      EXPECT_LT(distanceFromStartXY(s, i), dt) << "seed " << s.seed << " " << s.objects[i].model_id;
      // Does the xy segment start -> target centre pass through one of its box parts?
      const auto& m = ycbCatalog().at(s.objects[i].model_id);
      for (const auto& p : m.parts) {
        if (p.kind != PartKind::Box) continue;
        const Eigen::Isometry3d T_P_W = (s.objects[i].pose.T_W_O() * p.T_O_P).inverse();
        const double z = (s.objects[i].pose.T_W_O() * p.T_O_P).translation().z();
        for (int k = 0; k <= 4000 && !blocked; ++k) {
          const Eigen::Vector2d q = a + (b - a) * (k / 4000.0);
          const Eigen::Vector3d l = T_P_W * Eigen::Vector3d(q.x(), q.y(), z);
          blocked = (l.cwiseAbs().array() <= 0.5 * p.box_size_m.array()).all();
        }
      }
    }
    EXPECT_GE(taller, 1) << "seed " << s.seed;
    EXPECT_TRUE(blocked) << "seed " << s.seed;
  }
}

TEST(SceneGenerator, SameSeedSameSceneDifferentSeedsDiffer) {
  for (const SceneKind kind : kKinds) {
    SceneGenConfig cfg;
    cfg.kind = kind;
    cfg.seed = 42;
    const Scene a = generateScene(cfg), b = generateScene(cfg);
    EXPECT_TRUE(a == b);
    EXPECT_EQ(sceneToJsonText(a), sceneToJsonText(b));
    EXPECT_EQ(a.table.height_m, b.table.height_m);
    cfg.seed = 43;
    const Scene c = generateScene(cfg);
    EXPECT_FALSE(a == c);
    EXPECT_NE(sceneToJsonText(a), sceneToJsonText(c));
    EXPECT_NE(a.robot_start.yaw_rad, c.robot_start.yaw_rad);
  }
  std::set<std::string> texts;
  for (const Scene& s : scenesOf(SceneKind::Complex)) texts.insert(sceneToJsonText(s));
  EXPECT_EQ(texts.size(), scenesOf(SceneKind::Complex).size());
}

// The earlier scenes stay reachable: lying objects on a taller, wider table, packed by shape.
TEST(SceneGenerator, FlatStressConfigKeepsLyingObjectsAndDenseClutter) {
  int lying = 0, upright = 0, touching_boxes = 0, non_reference_targets = 0;
  for (int seed = 0; seed < 60; ++seed) {
    const Scene s = generateScene(flatStressSceneConfig(SceneKind::Complex, static_cast<std::uint64_t>(seed)));
    EXPECT_GE(s.table.height_m, 0.7);
    EXPECT_LE(s.table.height_m, 0.8);
    EXPECT_EQ(s.table.top_size_m, Eigen::Vector2d(0.8, 0.8));
    for (const auto& p : findCollisions(s)) ADD_FAILURE() << "seed " << seed << ": " << describe(p, s);
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const double zz = s.objects[i].pose.orientation.toRotationMatrix()(2, 2);
      EXPECT_TRUE(std::abs(zz - 1.0) < 1e-9 || std::abs(zz) < 1e-9) << zz;  // upright or on a face
      (zz > 0.5 ? upright : lying)++;
      for (std::size_t j = i + 1; j < s.objects.size(); ++j)
        touching_boxes += overlap(objectWorldAabb(s, i), objectWorldAabb(s, j)) ? 1 : 0;
    }
    const auto rb = s.target_rough_box, tb = targetAabb(s);
    EXPECT_LT((rb.size() - (tb.size() + Eigen::Vector3d(0.10, 0.10, 0.05))).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_GT(lying, 60);
  EXPECT_GT(upright, 60);
  EXPECT_GT(touching_boxes, 0);  // sparser than the shapes allow is the reference's rule only
  for (int seed = 0; seed < 60; ++seed) {  // any allowed object may be the target, also the last ones
    const Scene s = generateScene(flatStressSceneConfig(SceneKind::Simple, static_cast<std::uint64_t>(seed)));
    non_reference_targets += s.target_index >= 2 ? 1 : 0;
  }
  EXPECT_GT(non_reference_targets, 0);
}

TEST(SceneGenerator, WorldAlignedSpacingKeepsWorldBoxesApart) {
  SceneGenConfig cfg;
  cfg.object_spacing = ObjectSpacing::WorldAabb;
  int table_overlaps = 0;
  for (const SceneKind kind : kKinds)
    for (int seed = 0; seed < 40; ++seed) {
      cfg.kind = kind;
      cfg.seed = static_cast<std::uint64_t>(seed);
      const Scene s = generateScene(cfg);
      for (std::size_t i = 0; i < s.objects.size(); ++i)
        for (std::size_t j = i + 1; j < s.objects.size(); ++j) {
          EXPECT_FALSE(overlap(objectWorldAabb(s, i), objectWorldAabb(s, j))) << "seed " << seed;
          table_overlaps += overlap(tableFrameAabb(s, i), tableFrameAabb(s, j)) ? 1 : 0;
        }
    }
  EXPECT_GT(table_overlaps, 0);  // a different rule from the table-frame one
}

TEST(SceneGenerator, ClearErrorsForBadConfigsAndImpossiblePlacements) {
  SceneGenConfig cfg;
  cfg.table_height_min_m = 0.9;  // above max
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg = SceneGenConfig{};
  cfg.simple_object_ids.push_back("999_nothing");
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg = SceneGenConfig{};
  cfg.simple_object_ids = {"003_cracker_box"};  // never a target
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg = SceneGenConfig{};
  cfg.target_excluded_last_n = 4;  // nothing left to be the target
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg.target_excluded_last_n = -1;
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg = SceneGenConfig{};
  cfg.rough_target_offset_m = 0.05;  // beyond the margin: the box might miss the target
  EXPECT_THROW((void)generateScene(cfg), std::invalid_argument);
  cfg = flatStressSceneConfig();
  cfg.table_top_size_m = {0.15, 0.15};  // too small for the sugar box lying
  cfg.lying_probability = 1.0;
  cfg.max_object_attempts = 20;
  cfg.max_scene_attempts = 2;
  try {
    (void)generateScene(cfg);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seed 0"), std::string::npos) << what;
    EXPECT_NE(what.find("could not place"), std::string::npos) << what;
  }
}

TEST(SceneGenerator, WorldMeshesCoverTheScene) {
  const Scene& s = scenesOf(SceneKind::Complex).front();
  const auto meshes = objectWorldMeshes(s);
  ASSERT_EQ(meshes.size(), s.objects.size());
  std::size_t tris = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    ASSERT_FALSE(meshes[i].empty());
    tris += meshes[i].triangles.size();
    const auto b = objectWorldAabb(s, i).inflated(Eigen::Vector3d::Constant(1e-5));
    for (const auto& v : meshes[i].vertices) ASSERT_TRUE(b.contains(v.cast<double>())) << s.objects[i].model_id;
  }
  const auto world = sceneWorldMesh(s);
  const auto no_floor = sceneWorldMesh(s, ycbCatalog(), false);
  EXPECT_GT(world.triangles.size(), no_floor.triangles.size());
  EXPECT_GT(no_floor.triangles.size(), tris);  // table and obstacle boxes too
  float zmax = -1;
  for (const auto& v : no_floor.vertices) zmax = std::max(zmax, v.z());
  EXPECT_GT(zmax, static_cast<float>(s.table.height_m));
}

}  // namespace
