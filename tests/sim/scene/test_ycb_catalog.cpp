#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "apm/sim/object_model.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace {

using apm::sim::ycbCatalog;

void expectSize(const char* id, double x, double y, double z) {
  const auto& m = ycbCatalog().at(id);
  const Eigen::Vector3d s = apm::sim::modelAabb(m, Eigen::Isometry3d::Identity()).size();
  EXPECT_NEAR(s.x(), x, 1e-9) << id;
  EXPECT_NEAR(s.y(), y, 1e-9) << id;
  EXPECT_NEAR(s.z(), z, 1e-9) << id;
  EXPECT_EQ(m.nominal_size_m, s) << id;
}

TEST(YcbCatalog, HasTheTenObjectsWithYcbMasses) {
  const auto& c = ycbCatalog();
  ASSERT_EQ(c.models().size(), 10u);
  EXPECT_DOUBLE_EQ(c.at("003_cracker_box").mass_kg, 0.411);
  EXPECT_DOUBLE_EQ(c.at("004_sugar_box").mass_kg, 0.514);
  EXPECT_DOUBLE_EQ(c.at("006_mustard_bottle").mass_kg, 0.603);
  EXPECT_DOUBLE_EQ(c.at("008_pudding_box").mass_kg, 0.187);
  EXPECT_DOUBLE_EQ(c.at("009_gelatin_box").mass_kg, 0.097);
  EXPECT_DOUBLE_EQ(c.at("010_potted_meat_can").mass_kg, 0.370);
  EXPECT_DOUBLE_EQ(c.at("011_banana").mass_kg, 0.066);
  EXPECT_DOUBLE_EQ(c.at("021_bleach_cleanser").mass_kg, 1.131);
  EXPECT_DOUBLE_EQ(c.at("025_mug").mass_kg, 0.118);
  EXPECT_DOUBLE_EQ(c.at("061_foam_brick").mass_kg, 0.028);
  EXPECT_FALSE(c.at("003_cracker_box").may_be_target);
  EXPECT_FALSE(c.at("021_bleach_cleanser").may_be_target);
  for (const auto& m : c.models()) {
    EXPECT_EQ(m.validate(), "") << m.id;
    if (m.id != "003_cracker_box" && m.id != "021_bleach_cleanser") {
      EXPECT_TRUE(m.may_be_target) << m.id;
    }
    EXPECT_TRUE(m.resting_orientations.front().coeffs() == Eigen::Quaterniond::Identity().coeffs());
  }
  EXPECT_EQ(c.find("000_nothing"), nullptr);
  EXPECT_THROW((void)c.at("000_nothing"), std::out_of_range);
}

TEST(YcbCatalog, OuterDimensionsMatchTheYcbTable) {
  expectSize("003_cracker_box", 0.060, 0.158, 0.210);
  expectSize("004_sugar_box", 0.038, 0.089, 0.175);
  expectSize("006_mustard_bottle", 0.050, 0.085, 0.175);
  expectSize("008_pudding_box", 0.035, 0.110, 0.089);
  expectSize("009_gelatin_box", 0.028, 0.085, 0.073);
  expectSize("010_potted_meat_can", 0.050, 0.097, 0.082);
  expectSize("021_bleach_cleanser", 0.098, 0.065, 0.250);
  expectSize("025_mug", 0.117, 0.080, 0.082);  // 80 mm cup, 117 mm with the handle
  expectSize("061_foam_brick", 0.050, 0.075, 0.050);
  const Eigen::Vector3d banana = ycbCatalog().at("011_banana").nominal_size_m;
  EXPECT_NEAR(banana.x(), 0.190, 1e-9);
  EXPECT_NEAR(banana.z(), 0.036, 1e-9);
  EXPECT_GT(banana.y(), 0.045);  // curved
  EXPECT_LT(banana.y(), 0.070);
}

TEST(YcbCatalog, OriginAtBottomAndPartKinds) {
  for (const auto& m : ycbCatalog().models()) {
    const auto b = apm::sim::modelAabb(m, Eigen::Isometry3d::Identity());
    EXPECT_NEAR(b.min_m.z(), 0.0, 1e-12) << m.id;
  }
  const auto& mug = ycbCatalog().at("025_mug");
  EXPECT_EQ(mug.parts.front().kind, apm::sim::PartKind::Tube);
  EXPECT_NEAR(apm::sim::modelAabb(mug, Eigen::Isometry3d::Identity()).min_m.x(), -0.040, 1e-12);
  for (const auto& p : ycbCatalog().at("011_banana").parts) EXPECT_EQ(p.kind, apm::sim::PartKind::Capsule);
  EXPECT_GE(ycbCatalog().at("010_potted_meat_can").parts.size(), 3u);
  EXPECT_GE(ycbCatalog().at("006_mustard_bottle").parts.size(), 4u);
  EXPECT_GE(ycbCatalog().at("021_bleach_cleanser").parts.size(), 3u);
}

TEST(YcbCatalog, LyingOrientationRestsOnTheLargestFace) {
  const auto& sugar = ycbCatalog().at("004_sugar_box");
  ASSERT_EQ(sugar.resting_orientations.size(), 2u);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sugar.resting_orientations[1].toRotationMatrix();
  EXPECT_NEAR(apm::sim::modelAabb(sugar, T).size().z(), 0.038, 1e-9);
}

TEST(YcbCatalog, ExactBoundsOfRotatedCurvedParts) {
  // Cylinder lying along x: extents (h, 2r, 2r); capsule: (L + 2r, 2r, 2r).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto c = apm::sim::partAabb(apm::sim::ShapePart::cylinder(0.02, 0.1, Eigen::Isometry3d::Identity()), T);
  EXPECT_NEAR(c.size().x(), 0.1, 1e-12);
  EXPECT_NEAR(c.size().y(), 0.04, 1e-12);
  EXPECT_NEAR(c.size().z(), 0.04, 1e-12);
  const auto k = apm::sim::partAabb(apm::sim::ShapePart::capsule(0.02, 0.1, Eigen::Isometry3d::Identity()), T);
  EXPECT_NEAR(k.size().x(), 0.14, 1e-12);
  EXPECT_NEAR(k.size().z(), 0.04, 1e-12);
}

TEST(YcbCatalog, MeshesAreNonEmptyAndInsideTheBounds) {
  for (const auto& m : ycbCatalog().models()) {
    const auto mesh = apm::sim::modelMesh(m);
    ASSERT_FALSE(mesh.empty()) << m.id;
    const auto b = apm::sim::modelAabb(m, Eigen::Isometry3d::Identity()).inflated(Eigen::Vector3d::Constant(1e-6));
    for (const auto& v : mesh.vertices) EXPECT_TRUE(b.contains(v.cast<double>())) << m.id;
  }
}

TEST(ObjectCatalog, RejectsDuplicatesAndInvalidModels) {
  apm::sim::ObjectCatalog c = apm::sim::makeYcbCatalog();
  EXPECT_THROW(c.add(c.at("025_mug")), std::invalid_argument);
  apm::sim::ObjectModel bad = c.at("025_mug");
  bad.id.append("_modified");
  bad.parts[0].inner_radius_m = 0.05;  // larger than the outer radius
  EXPECT_THROW(c.add(bad), std::invalid_argument);
}

}  // namespace
