// The Bullet grasp judge on hand-built scenes: one table, one or two YCB objects, grasps placed
// from the objects' known geometry.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "apm/sim/grasp_judge.hpp"

namespace apm::sim {
namespace {

constexpr double kTop_m = 0.75;     // Table default height_m
constexpr double kGap_m = 1e-4;     // objects rest this far above the top, as the generator does
const Eigen::Vector2d kTableXY{1.0, 0.0};

Scene tableScene() {
  Scene s;
  s.table.center_xy_m = kTableXY;
  return s;
}

// Adds model `id` with orientation R_W_O on the table, its bounds centred on (x, y) and its
// lowest point kGap_m above the top; returns its index.
int place(Scene& s, const std::string& id, double x, double y, const Eigen::Matrix3d& R_W_O,
          const ObjectCatalog& catalog = ycbCatalog()) {
  SceneObject o;
  o.model_id = id;
  o.pose.orientation = Eigen::Quaterniond(R_W_O);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_W_O;
  const core::Aabb box = modelAabb(catalog.at(id), T);
  o.pose.position_m = Eigen::Vector3d(x - box.center().x(), y - box.center().y(),
                                      kTop_m + kGap_m - box.min_m.z());
  s.objects.push_back(o);
  return static_cast<int>(s.objects.size()) - 1;
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// VGN frame from the closing axis y and the approach z (x = y cross z).
Eigen::Isometry3d grasp(const Eigen::Vector3d& centre, const Eigen::Vector3d& closing,
                        const Eigen::Vector3d& approach) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d y = closing.normalized();
  const Eigen::Vector3d z = approach.normalized();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = centre;
  return T;
}

// Sugar box (0.038 x 0.089 x 0.175) upright at the table centre, approached horizontally along
// +y and closed across its 38 mm side at mid-height, the contacts 25 mm inside its near face
// (the palm, 30 mm behind the contacts, stays 5 mm clear).
Eigen::Isometry3d sugarBoxSideGrasp(double shift_x_m = 0.0) {
  const Eigen::Vector3d centre(kTableXY.x() + shift_x_m, -0.0445 + 0.025, kTop_m + 0.0875);
  return grasp(centre, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
}

Scene sugarBoxScene(const std::string& id = "004_sugar_box",
                    const ObjectCatalog& catalog = ycbCatalog()) {
  Scene s = tableScene();
  place(s, id, kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity(), catalog);
  return s;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(GraspJudge, NamesJudgements) {
  EXPECT_STREQ(toString(GraspJudgement::Success), "success");
  EXPECT_STREQ(toString(GraspJudgement::Slipped), "slipped");
  EXPECT_STREQ(toString(GraspJudgement::Collided), "collided");
  EXPECT_STREQ(toString(GraspJudgement::Missed), "missed");
}

TEST(GraspJudge, AntipodalSideGraspOfSugarBoxSucceeds) {
  const GraspJudgeResult r = judgeGrasp(sugarBoxScene(), sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(r.judgement, GraspJudgement::Success) << r.detail;
  EXPECT_NEAR(r.closed_opening_m, 0.038, 0.002) << r.detail;
  EXPECT_NEAR(r.final_opening_m, 0.038, 0.002) << r.detail;
  EXPECT_NEAR(r.target_lift_m, 0.05, 0.005) << r.detail;
  EXPECT_GT(r.sim_steps, 0);
  EXPECT_NE(r.detail.find("object 0 (004_sugar_box, the target)"), std::string::npos) << r.detail;
}

TEST(GraspJudge, TopGraspOfFoamBrickSucceeds) {
  // 0.050 x 0.075 x 0.050, closed across x from above, contacts 25 mm below its top.
  Scene s = tableScene();
  place(s, "061_foam_brick", kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity());
  const Eigen::Vector3d centre(kTableXY.x(), kTableXY.y(), kTop_m + 0.025);
  const GraspJudgeResult r =
      judgeGrasp(s, grasp(centre, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()), 0.05);
  EXPECT_EQ(r.judgement, GraspJudgement::Success) << r.detail;
  EXPECT_NEAR(r.final_opening_m, 0.05, 0.002) << r.detail;
  EXPECT_NEAR(r.target_lift_m, 0.05, 0.005) << r.detail;
}

TEST(GraspJudge, FingersIntoTheTableCollide) {
  // Gelatin box lying on its largest face: 28 mm tall, 73 mm along x. Closed across x from
  // above with the contacts at its mid-height, the fingertips (20 mm past the contacts) end 6 mm
  // inside the table top while the palm stays above the box.
  Scene s = tableScene();
  place(s, "009_gelatin_box", kTableXY.x(), kTableXY.y(),
        ycbCatalog().at("009_gelatin_box").resting_orientations.at(1).toRotationMatrix());
  const Eigen::Vector3d centre(kTableXY.x(), kTableXY.y(), kTop_m + 0.014);
  const GraspJudgeResult r =
      judgeGrasp(s, grasp(centre, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()), 0.073);
  EXPECT_EQ(r.judgement, GraspJudgement::Collided) << r.detail;
  EXPECT_NE(r.detail.find("finger -y vs table top"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("finger +y vs table top"), std::string::npos) << r.detail;
  EXPECT_EQ(r.detail.find("object"), std::string::npos) << r.detail;  // the box itself is clear
  EXPECT_EQ(r.detail.find("palm"), std::string::npos) << r.detail;
  EXPECT_EQ(r.sim_steps, 0);

  // 8 mm higher the tips clear the top by 2 mm, and the grasp holds.
  const GraspJudgeResult higher = judgeGrasp(
      s, grasp(centre + Eigen::Vector3d(0, 0, 0.008), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()), 0.073);
  EXPECT_EQ(higher.judgement, GraspJudgement::Success) << higher.detail;
  EXPECT_NEAR(higher.final_opening_m, 0.073, 0.002) << higher.detail;
}

TEST(GraspJudge, FingerIntoANeighbourCollides) {
  // A cracker box (60 mm along x, 210 mm tall) 6 mm beside the sugar box's +x face: the +y
  // finger (x in [+40, +50] mm from the sugar box's centre) sweeps through it.
  Scene s = sugarBoxScene();
  place(s, "003_cracker_box", kTableXY.x() + 0.019 + 0.006 + 0.030, kTableXY.y(),
        Eigen::Matrix3d::Identity());
  const GraspJudgeResult r = judgeGrasp(s, sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(r.judgement, GraspJudgement::Collided) << r.detail;
  EXPECT_NE(r.detail.find("finger +y vs object 1 (003_cracker_box)"), std::string::npos) << r.detail;
  EXPECT_EQ(r.detail.find("finger -y"), std::string::npos) << r.detail;

  // 3 cm further out the path is clear (5 mm) and the sugar box is picked.
  s.objects[1].pose.position_m.x() += 0.03;
  const GraspJudgeResult clear = judgeGrasp(s, sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(clear.judgement, GraspJudgement::Success) << clear.detail;
}

TEST(GraspJudge, PalmIntoTheTargetCollides) {
  // Contacts 40 mm inside the near face: the palm (30 mm behind them) ends 10 mm inside the box.
  const Eigen::Vector3d centre(kTableXY.x(), -0.0445 + 0.04, kTop_m + 0.0875);
  const GraspJudgeResult r =
      judgeGrasp(sugarBoxScene(), grasp(centre, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()), 0.038);
  EXPECT_EQ(r.judgement, GraspJudgement::Collided) << r.detail;
  EXPECT_NE(r.detail.find("palm vs object 0 (004_sugar_box, the target)"), std::string::npos) << r.detail;
}

TEST(GraspJudge, GraspBesideTheObjectMisses) {
  const GraspJudgeResult r = judgeGrasp(sugarBoxScene(), sugarBoxSideGrasp(0.15), 0.038);
  EXPECT_EQ(r.judgement, GraspJudgement::Missed) << r.detail;
  EXPECT_LT(r.closed_opening_m, 0.1 * 0.08) << r.detail;
  EXPECT_NE(r.detail.find("fingers closed fully"), std::string::npos) << r.detail;
  EXPECT_EQ(r.target_lift_m, 0.0);
}

// Adds a plain box model (x, y, z) of mass_kg standing on its z face.
void addBox(ObjectCatalog& catalog, const std::string& id, const Eigen::Vector3d& size_m,
            double mass_kg) {
  ObjectModel m;
  m.id = id;
  m.mass_kg = mass_kg;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.5 * size_m.z();
  m.parts = {ShapePart::box(size_m, T)};
  catalog.add(m);
}

// Closed along x from above, contacts 25 mm below the top of object 0.
GraspJudgeResult topGrasp(const Scene& s, double height_m, double width_m,
                          const GraspJudgeConfig& config = {},
                          const ObjectCatalog& catalog = ycbCatalog()) {
  const Eigen::Vector3d centre(kTableXY.x(), kTableXY.y(), kTop_m + height_m - 0.025);
  return judgeGrasp(s, grasp(centre, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()), width_m,
                    {}, config, catalog);
}

// Fingers on two opposite vertical edges of a box turned 45 deg about z. Rigid-body statics
// decide, and the judge reproduces them: a box of footprint a x b (a <= b) has its two corner
// contacts (b - a) / sqrt(2) apart across the closing axis, so the squeeze F makes a couple
// F (b - a) / sqrt(2); friction at the corners resists up to mu F (a + b) / sqrt(2). The box stays
// on its corners while mu > (b - a) / (a + b) and otherwise turns until a face lies on the
// fingers. Either way it is then held: with 28 N per finger neither ends as Slipped or Missed.
TEST(GraspJudge, DiagonalGraspAcrossBoxCornersFollowsStatics) {
  ObjectCatalog catalog = makeYcbCatalog();
  addBox(catalog, "box_40x60", {0.04, 0.06, 0.08}, 0.2);  // corners 70.7 mm apart at 45 deg
  const auto diagonal = [&](const std::string& id, const Eigen::Matrix3d& R_rest) {
    Scene s = tableScene();
    place(s, id, kTableXY.x(), kTableXY.y(), Rz(std::numbers::pi / 4) * R_rest, catalog);
    return s;
  };

  // Square footprint (foam brick on its 50 x 50 side): the corner forces are collinear through
  // the centre, no couple; it is lifted by its edges.
  const Eigen::Matrix3d on_side =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const GraspJudgeResult square = topGrasp(diagonal("061_foam_brick", on_side), 0.075, 0.0707, {}, catalog);
  EXPECT_EQ(square.judgement, GraspJudgement::Success) << square.detail;
  EXPECT_NEAR(square.closed_opening_m, 0.05 * std::sqrt(2.0), 0.002) << square.detail;

  // 40 x 60: (b - a) / (a + b) = 0.2. Above that friction it stays on its corners ...
  const Scene rect = diagonal("box_40x60", Eigen::Matrix3d::Identity());
  GraspJudgeConfig grippy;
  grippy.static_friction = 0.3;
  grippy.dynamic_friction = 0.3;
  const GraspJudgeResult corners = topGrasp(rect, 0.08, 0.0707, grippy, catalog);
  EXPECT_EQ(corners.judgement, GraspJudgement::Success) << corners.detail;
  EXPECT_NEAR(corners.closed_opening_m, 0.0707, 0.002) << corners.detail;
  // ... below it the couple turns it onto its 40 mm faces, where it is held.
  GraspJudgeConfig slippery;
  slippery.static_friction = 0.15;
  slippery.dynamic_friction = 0.15;
  const GraspJudgeResult turned = topGrasp(rect, 0.08, 0.0707, slippery, catalog);
  EXPECT_NE(turned.judgement, GraspJudgement::Collided) << turned.detail;
  EXPECT_NEAR(turned.closed_opening_m, 0.04, 0.002) << turned.detail;
  EXPECT_EQ(turned.judgement, GraspJudgement::Success) << turned.detail;
}

TEST(GraspJudge, HeavyObjectWithLowFrictionSlips) {
  ObjectCatalog catalog = makeYcbCatalog();
  for (const double kg : {3.0, 5.0}) {
    ObjectModel heavy = catalog.at("004_sugar_box");
    heavy.id = "004_sugar_box_" + std::to_string(static_cast<int>(kg)) + "kg";
    heavy.mass_kg = kg;
    catalog.add(heavy);
  }
  const auto withFriction = [](double mu) {
    GraspJudgeConfig config;
    config.static_friction = mu;
    config.dynamic_friction = std::min(mu, config.dynamic_friction);
    return config;
  };
  // 2 fingers x 0.1 x 28 N = 5.6 N of friction against 49 N of weight.
  const GraspJudgeResult r = judgeGrasp(sugarBoxScene("004_sugar_box_5kg", catalog),
                                        sugarBoxSideGrasp(), 0.038, {}, withFriction(0.1), catalog);
  EXPECT_EQ(r.judgement, GraspJudgement::Slipped) << r.detail;
  EXPECT_NEAR(r.closed_opening_m, 0.038, 0.002) << r.detail;  // it did close on the box
  EXPECT_LT(r.target_lift_m, 0.6 * 0.05) << r.detail;
  EXPECT_NE(r.detail.find("004_sugar_box_5kg, the target"), std::string::npos) << r.detail;

  // The force bound is real: with the reference friction, 2 x 0.7 x 28 N = 39 N holds 3 kg
  // (29 N) but not 5 kg (49 N). From above, so the box hangs below the contacts instead of
  // levering out of them, as the 3 kg box does in the side grasp (its centre of mass is 25 mm
  // ahead of the contacts).
  const GraspJudgeResult three = topGrasp(sugarBoxScene("004_sugar_box_3kg", catalog), 0.175,
                                          0.038, withFriction(0.7), catalog);
  EXPECT_EQ(three.judgement, GraspJudgement::Success) << three.detail;
  const GraspJudgeResult five = topGrasp(sugarBoxScene("004_sugar_box_5kg", catalog), 0.175,
                                         0.038, withFriction(0.7), catalog);
  EXPECT_EQ(five.judgement, GraspJudgement::Slipped) << five.detail;
}

TEST(GraspJudge, SameInputsGiveBitIdenticalResults) {
  Scene s = sugarBoxScene();
  place(s, "061_foam_brick", kTableXY.x() + 0.1, kTableXY.y() + 0.05, Rz(0.3));
  const GraspJudgeResult a = judgeGrasp(s, sugarBoxSideGrasp(0.002), 0.038);
  const GraspJudgeResult b = judgeGrasp(s, sugarBoxSideGrasp(0.002), 0.038);
  EXPECT_EQ(a.judgement, b.judgement);
  EXPECT_EQ(a.detail, b.detail);
  EXPECT_EQ(a.sim_steps, b.sim_steps);
  EXPECT_TRUE(sameBits(a.final_opening_m, b.final_opening_m));
  EXPECT_TRUE(sameBits(a.closed_opening_m, b.closed_opening_m));
  EXPECT_TRUE(sameBits(a.target_lift_m, b.target_lift_m));
}

TEST(GraspJudge, ParallelCallsMatchSerialOnes) {
  const Scene s = sugarBoxScene();
  const GraspJudgeResult serial = judgeGrasp(s, sugarBoxSideGrasp(), 0.038);
  GraspJudgeResult r1, r2;
  std::thread t1([&] { r1 = judgeGrasp(s, sugarBoxSideGrasp(), 0.038); });
  std::thread t2([&] { r2 = judgeGrasp(s, sugarBoxSideGrasp(), 0.038); });
  t1.join();
  t2.join();
  for (const GraspJudgeResult* r : {&r1, &r2}) {
    EXPECT_EQ(r->detail, serial.detail);
    EXPECT_TRUE(sameBits(r->target_lift_m, serial.target_lift_m));
    EXPECT_TRUE(sameBits(r->final_opening_m, serial.final_opening_m));
  }
}

TEST(GraspJudge, SideGraspOfPottedMeatCanSucceeds) {
  // 0.050 x 0.097 x 0.082 rounded box: a 47 mm flat middle and two r = 25 mm half-cylinder ends.
  // Approached along -y into one rounded end and closed across its 50 mm, the contacts on the
  // end cylinder's axis (y = +23.5 mm), so each finger lies along the flat side and the
  // cylinder's tangent line.
  Scene s = tableScene();
  place(s, "010_potted_meat_can", kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity());
  const Eigen::Vector3d centre(kTableXY.x(), kTableXY.y() + 0.0235, kTop_m + 0.041);
  const GraspJudgeResult r =
      judgeGrasp(s, grasp(centre, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()), 0.05);
  EXPECT_EQ(r.judgement, GraspJudgement::Success) << r.detail;
  EXPECT_NEAR(r.final_opening_m, 0.05, 0.002) << r.detail;
  EXPECT_NEAR(r.target_lift_m, 0.05, 0.005) << r.detail;
}

TEST(GraspJudge, SideGraspOfPlainCylinderSucceeds) {
  // A 60 mm can (one btCylinderShapeZ), grasped from the side across its axis: line contacts on
  // the curved surface only.
  ObjectCatalog catalog = makeYcbCatalog();
  ObjectModel can;
  can.id = "test_can_60mm";
  can.mass_kg = 0.35;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.05;
  can.parts = {ShapePart::cylinder(0.03, 0.10, T)};
  catalog.add(can);
  Scene s = tableScene();
  place(s, can.id, kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity(), catalog);
  const Eigen::Vector3d centre(kTableXY.x(), kTableXY.y(), kTop_m + 0.05);
  const GraspJudgeResult r = judgeGrasp(
      s, grasp(centre, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()), 0.06, {}, {}, catalog);
  EXPECT_EQ(r.judgement, GraspJudgement::Success) << r.detail;
  EXPECT_NEAR(r.final_opening_m, 0.06, 0.002) << r.detail;
  EXPECT_NEAR(r.target_lift_m, 0.05, 0.005) << r.detail;
}

TEST(GraspJudge, MeshPartIsGraspedAsItsConvexHull) {
  // A 50 x 50 x 80 mm box given as a triangle mesh whose vertices sit above the part origin (so
  // the hull must be re-centred on its centroid for the mass properties). Bullet grows a convex
  // hull by its margin (1 mm), so the fingers stop at 52 mm.
  core::TriangleMesh mesh = partMesh(ShapePart::box({0.05, 0.05, 0.08}, Eigen::Isometry3d::Identity()));
  for (auto& v : mesh.vertices) v.z() += 0.04f;
  ObjectCatalog catalog = makeYcbCatalog();
  ObjectModel m;
  m.id = "test_mesh_box";
  m.mass_kg = 0.3;
  m.parts = {ShapePart::meshPart(std::make_shared<const core::TriangleMesh>(mesh),
                                 Eigen::Isometry3d::Identity())};
  catalog.add(m);
  Scene s = tableScene();
  place(s, m.id, kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity(), catalog);
  const GraspJudgeResult r = topGrasp(s, 0.08, 0.05, {}, catalog);
  EXPECT_EQ(r.judgement, GraspJudgement::Success) << r.detail;
  EXPECT_NEAR(r.final_opening_m, 0.052, 0.0015) << r.detail;
  EXPECT_NEAR(r.target_lift_m, 0.05, 0.005) << r.detail;
}

TEST(GraspJudge, MugRimPinchIsTooNarrowToCount) {
  // Fingers straddle the mug's 4 mm wall from above (the tube as a ring of boxes). The outer
  // finger rests on the convex outside (r = 40 mm), the flat inner finger on the concave inside
  // at its edges, 10 mm either side of the centre line, where the wall is at
  // sqrt(36^2 - 10^2) = 34.6 mm: 5.4 mm, below VGN's 10 % of the 80 mm opening.
  Scene s = tableScene();
  place(s, "025_mug", kTableXY.x(), kTableXY.y(), Eigen::Matrix3d::Identity());
  // The mug's bounds include its handle (+x): put the cup's axis back at the table centre.
  s.objects[0].pose.position_m.x() = kTableXY.x();
  const Eigen::Vector3d centre(kTableXY.x() - 0.038, kTableXY.y(), kTop_m + 0.082 - 0.015);
  const GraspJudgeResult r =
      judgeGrasp(s, grasp(centre, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()), 0.004);
  EXPECT_EQ(r.judgement, GraspJudgement::Missed) << r.detail;
  EXPECT_NEAR(r.closed_opening_m, 0.040 - std::sqrt(0.036 * 0.036 - 0.010 * 0.010), 0.001) << r.detail;
  EXPECT_NE(r.detail.find("touching object 0 (025_mug, the target)"), std::string::npos) << r.detail;
}

// The reference criterion does not ask which object is between the fingers: a grasp on the
// target's neighbour lifts the neighbour, which the physical criterion calls slipped (the target
// stayed) and the reference one a success (the fingers did not close fully).
TEST(GraspJudgeBothCriteria, GraspOnANeighbourIsAReferenceSuccessButPhysicallySlipped) {
  Scene s = sugarBoxScene();  // object 0, the target
  constexpr double kNeighbourDx_m = 0.2;
  place(s, "004_sugar_box", kTableXY.x() + kNeighbourDx_m, kTableXY.y(), Eigen::Matrix3d::Identity());
  const GraspJudgements j = judgeGraspBothCriteria(s, sugarBoxSideGrasp(kNeighbourDx_m), 0.038);
  EXPECT_EQ(j.physical.judgement, GraspJudgement::Slipped) << j.physical.detail;
  EXPECT_NEAR(j.physical.target_lift_m, 0.0, 0.002) << j.physical.detail;
  EXPECT_EQ(j.reference.judgement, GraspJudgement::Success) << j.reference.detail;
  EXPECT_NEAR(j.reference.final_opening_m, 0.038, 0.002) << j.reference.detail;
  EXPECT_NE(j.reference.detail.find("object 1 (004_sugar_box)"), std::string::npos)
      << j.reference.detail;
}

TEST(GraspJudgeBothCriteria, AgreeOnAGoodGraspAndOnAMiss) {
  const GraspJudgements good = judgeGraspBothCriteria(sugarBoxScene(), sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(good.physical.judgement, GraspJudgement::Success) << good.physical.detail;
  EXPECT_EQ(good.reference.judgement, GraspJudgement::Success) << good.reference.detail;
  // The physical verdict is the one judgeGrasp gives on its own.
  const GraspJudgeResult alone = judgeGrasp(sugarBoxScene(), sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(alone.detail, good.physical.detail);
  EXPECT_TRUE(sameBits(alone.target_lift_m, good.physical.target_lift_m));

  const GraspJudgements beside =
      judgeGraspBothCriteria(sugarBoxScene(), sugarBoxSideGrasp(0.15), 0.038);
  EXPECT_EQ(beside.physical.judgement, GraspJudgement::Missed) << beside.physical.detail;
  EXPECT_EQ(beside.reference.judgement, GraspJudgement::Missed) << beside.reference.detail;
  EXPECT_LE(beside.reference.final_opening_m, 0.005) << beside.reference.detail;
}

// The reference teleports the arm: a gripper swept through a neighbour on the way in is a
// physical collision, but the reference still closes the fingers on the target and lifts it.
TEST(GraspJudgeBothCriteria, ApproachCollisionCountsOnlyPhysically) {
  Scene s = sugarBoxScene();
  place(s, "003_cracker_box", kTableXY.x() + 0.019 + 0.006 + 0.030, kTableXY.y(),
        Eigen::Matrix3d::Identity());
  const GraspJudgements j = judgeGraspBothCriteria(s, sugarBoxSideGrasp(), 0.038);
  EXPECT_EQ(j.physical.judgement, GraspJudgement::Collided) << j.physical.detail;
  EXPECT_NE(j.physical.detail.find("finger +y vs object 1 (003_cracker_box)"), std::string::npos);
  EXPECT_GT(j.reference.sim_steps, 0);
  EXPECT_GT(j.reference.final_opening_m, 0.005) << j.reference.detail;
  EXPECT_EQ(j.reference.judgement, GraspJudgement::Success) << j.reference.detail;
}

TEST(GraspJudge, ConfigValidateRejectsNonsense) {
  EXPECT_EQ(GraspJudgeConfig{}.validate(), "");
  const auto rejects = [](auto mutate, const char* field) {
    GraspJudgeConfig c;
    mutate(c);
    const std::string e = c.validate();
    EXPECT_NE(e.find(field), std::string::npos) << field << ": '" << e << "'";
  };
  rejects([](GraspJudgeConfig& c) { c.finger_force_n = -1.0; }, "finger_force_n");
  rejects([](GraspJudgeConfig& c) { c.time_step_s = 0.0; }, "time_step_s");
  rejects([](GraspJudgeConfig& c) { c.time_step_s = 0.5; }, "time_step_s");
  rejects([](GraspJudgeConfig& c) { c.static_friction = 0.0; }, "static_friction");
  rejects([](GraspJudgeConfig& c) { c.dynamic_friction = 0.8; }, "dynamic_friction");
  rejects([](GraspJudgeConfig& c) { c.lift_m = std::nan(""); }, "lift_m");
  rejects([](GraspJudgeConfig& c) { c.min_opening_fraction = 1.0; }, "min_opening_fraction");
  rejects([](GraspJudgeConfig& c) { c.success_lift_fraction = 0.0; }, "success_lift_fraction");
  rejects([](GraspJudgeConfig& c) { c.solver_iterations = 0; }, "solver_iterations");
  rejects([](GraspJudgeConfig& c) { c.tube_wall_segments = 3; }, "tube_wall_segments");

  GraspJudgeConfig bad;
  bad.finger_force_n = -1.0;
  EXPECT_THROW(judgeGrasp(sugarBoxScene(), sugarBoxSideGrasp(), 0.038, {}, bad), std::invalid_argument);
  Scene no_target = sugarBoxScene();
  no_target.target_index = 3;
  EXPECT_THROW(judgeGrasp(no_target, sugarBoxSideGrasp(), 0.038), std::out_of_range);
  EXPECT_THROW(judgeGrasp(sugarBoxScene(), sugarBoxSideGrasp(), -0.01), std::invalid_argument);
}

}  // namespace
}  // namespace apm::sim
