// The detectors' shared admissibility filters against hand-computed cases: VGN's gripper
// (d = 5 cm fingers reaching t = 2 cm past the contacts), the height limit at z = 0.04 m (a TSDF
// origin 1 cm above a table at z = 0, plus 3 cm).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/grasp_admissibility.hpp"
#include "apm/core/vgn_grasp_detector.hpp"

namespace {

using apm::core::Aabb;
using apm::core::GraspFilterPoints;
using apm::core::GraspFilters;
using apm::core::graspAdmissible;

constexpr double kMinZ = 0.04;
const Aabb kWide{{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};

GraspFilters filters(GraspFilterPoints points) {
  GraspFilters f;
  f.points = points;
  f.min_z_W = kMinZ;
  return f;
}

// A grasp closing along world y, approaching along +x tilted down by `down_deg`, centred at c.
Eigen::Isometry3d grasp(double down_deg, const Eigen::Vector3d& c) {
  const double a = down_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d z(std::cos(a), 0.0, -std::sin(a));
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << y.cross(z), y, z;
  T.translation() = c;
  return T;
}

bool admissible(const Eigen::Isometry3d& T, GraspFilterPoints p, const Aabb& box = kWide) {
  return graspAdmissible(T, box, filters(p));
}

TEST(GraspAdmissibility, PointsLieOnTheApproachAxis) {
  const Eigen::Isometry3d T = grasp(30.0, {0.3, 0.2, 0.1});
  const apm::core::GripperModel g;
  const Eigen::Vector3d z = T.linear().col(2);
  EXPECT_LT((apm::core::fingerBase_W(T, g) - (T.translation() - 0.03 * z)).norm(), 1e-15);
  EXPECT_LT((apm::core::fingertip_W(T, g) - (T.translation() + 0.02 * z)).norm(), 1e-15);
  // The finger base is VGN's grasp origin.
  Eigen::Isometry3d T_vgn = T;
  T_vgn.translation() = Eigen::Vector3d(-0.1, 0.5, 0.9);
  const Eigen::Isometry3d T_G = apm::core::vgnFingerBaseToGrasp(T_vgn, g);
  EXPECT_LT((apm::core::fingerBase_W(T_G, g) - T_vgn.translation()).norm(), 1e-12);
  EXPECT_LT((apm::core::fingertip_W(T_G, g) - (T_vgn.translation() + 0.05 * z)).norm(), 1e-12);
  // Which point each rule tests.
  using apm::core::boxFilterPoint_W;
  using apm::core::heightFilterPoint_W;
  EXPECT_EQ(heightFilterPoint_W(T, g, GraspFilterPoints::Reference), apm::core::fingerBase_W(T, g));
  EXPECT_EQ(boxFilterPoint_W(T, g, GraspFilterPoints::Reference), apm::core::fingertip_W(T, g));
  EXPECT_EQ(heightFilterPoint_W(T, g, GraspFilterPoints::ContactCentre), T.translation());
  EXPECT_EQ(boxFilterPoint_W(T, g, GraspFilterPoints::ContactCentre), T.translation());
}

TEST(GraspAdmissibility, SideGraspBelowTheLimitFailsUnderBothRules) {
  // Horizontal approach: the finger base is at the centre's height, 0.03 < 0.04.
  const Eigen::Isometry3d T = grasp(0.0, {0.0, 0.0, 0.03});
  EXPECT_FALSE(admissible(T, GraspFilterPoints::Reference));
  EXPECT_FALSE(admissible(T, GraspFilterPoints::ContactCentre));
  // 1 cm above the limit both pass.
  EXPECT_TRUE(admissible(grasp(0.0, {0.0, 0.0, 0.05}), GraspFilterPoints::Reference));
  EXPECT_TRUE(admissible(grasp(0.0, {0.0, 0.0, 0.05}), GraspFilterPoints::ContactCentre));
}

TEST(GraspAdmissibility, TiltedDownGraspBelowTheLimitPassesOnlyUnderTheReference) {
  // 45 deg down, centre at 0.025 (1.5 cm below the limit): the finger base is
  // 0.03 * sin 45 = 0.0212 higher, at 0.0462 > 0.04.
  const Eigen::Isometry3d T = grasp(45.0, {0.0, 0.0, 0.025});
  EXPECT_TRUE(admissible(T, GraspFilterPoints::Reference));
  EXPECT_FALSE(admissible(T, GraspFilterPoints::ContactCentre));
  // 30 deg down lifts the base by 0.015: a centre at 0.025 is the least that passes.
  EXPECT_FALSE(admissible(grasp(30.0, {0.0, 0.0, 0.0249}), GraspFilterPoints::Reference));
  EXPECT_TRUE(admissible(grasp(30.0, {0.0, 0.0, 0.0251}), GraspFilterPoints::Reference));
  // At 45 deg a centre at 0.018 (the middle of a 36 mm round object) leaves the base at 0.0392.
  EXPECT_FALSE(admissible(grasp(45.0, {0.0, 0.0, 0.018}), GraspFilterPoints::Reference));
}

TEST(GraspAdmissibility, CentreOutsideTheBoxWithTheFingertipInsidePassesOnlyUnderTheReference) {
  const Aabb box{{0.0, 0.0, 0.0}, {0.1, 0.1, 0.2}};
  // Approaching along -x from 5 mm outside the box's +x face: the fingertip is 1.5 cm inside.
  Eigen::Isometry3d T = grasp(0.0, {0.105, 0.05, 0.1});
  T.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()) * T.linear();
  ASSERT_LT(T.linear().col(2).x(), -0.999);
  EXPECT_TRUE(admissible(T, GraspFilterPoints::Reference, box));
  EXPECT_FALSE(admissible(T, GraspFilterPoints::ContactCentre, box));
  // The converse: centre 5 mm inside the +x face approaching along +x, fingertip 1.5 cm out.
  const Eigen::Isometry3d out = grasp(0.0, {0.095, 0.05, 0.1});
  EXPECT_FALSE(admissible(out, GraspFilterPoints::Reference, box));
  EXPECT_TRUE(admissible(out, GraspFilterPoints::ContactCentre, box));
}

TEST(GraspAdmissibility, AHeightPointExactlyAtTheLimitFailsWhateverTheRounding) {
  // VGN's finger bases lie on voxel layers, one of them exactly at the limit: recomputed from our
  // grasp frame they land a rounding error above or below it; every one fails.
  const apm::core::GripperModel g;
  for (int n = 0; n < 64; ++n) {
    Eigen::Isometry3d T_vgn = Eigen::Isometry3d::Identity();
    T_vgn.linear() = Eigen::AngleAxisd(0.1 * n, Eigen::Vector3d(0.3, -0.2, 1.0).normalized()).toRotationMatrix() *
                     grasp(50.0, Eigen::Vector3d::Zero()).linear();
    T_vgn.translation() = Eigen::Vector3d(0.0075 * n, 0.1, 0.01 + 4 * 0.0075);
    ASSERT_EQ(T_vgn.translation().z(), 0.01 + 0.03);
    GraspFilters f = filters(GraspFilterPoints::Reference);
    f.min_z_W = 0.01 + 0.03;
    const Eigen::Isometry3d T_G = apm::core::vgnFingerBaseToGrasp(T_vgn, g);
    EXPECT_FALSE(graspAdmissible(T_G, kWide, f)) << n;
    T_vgn.translation().z() += 1e-6;
    EXPECT_TRUE(graspAdmissible(apm::core::vgnFingerBaseToGrasp(T_vgn, g), kWide, f)) << n;
  }
  EXPECT_FALSE(admissible(grasp(0.0, {0.0, 0.0, kMinZ}), GraspFilterPoints::ContactCentre));
}

TEST(GraspAdmissibility, OrientationFiltersApplyUnderBothRules) {
  for (const GraspFilterPoints p : {GraspFilterPoints::Reference, GraspFilterPoints::ContactCentre}) {
    const Eigen::Vector3d c(0.0, 0.0, 0.3);
    EXPECT_FALSE(admissible(grasp(-10.0, c), p));  // from below: z_W.z = sin 10 > 0
    EXPECT_TRUE(admissible(grasp(0.0, c), p));     // horizontal: z_W.z = 0, not above 0
    GraspFilters f = filters(p);
    f.max_approach_up_z = 0.2;
    EXPECT_TRUE(graspAdmissible(grasp(-10.0, c), kWide, f));
    // Top grasps: 60 deg down (z_W.z = -0.866) only when they are rejected; 40 deg never.
    EXPECT_TRUE(admissible(grasp(60.0, c), p));
    f = filters(p);
    f.reject_top_grasps = true;
    EXPECT_FALSE(graspAdmissible(grasp(60.0, c), kWide, f));
    EXPECT_TRUE(graspAdmissible(grasp(40.0, c), kWide, f));
  }
}

TEST(GraspAdmissibility, NamesRoundTripAndAnUnknownNameIsNamed) {
  EXPECT_EQ(apm::core::toString(GraspFilterPoints::Reference), "reference");
  EXPECT_EQ(apm::core::toString(GraspFilterPoints::ContactCentre), "contact_centre");
  for (const GraspFilterPoints p : {GraspFilterPoints::Reference, GraspFilterPoints::ContactCentre})
    EXPECT_EQ(apm::core::graspFilterPointsFromString(apm::core::toString(p)), p);
  try {
    (void)apm::core::graspFilterPointsFromString("fingertips");
    ADD_FAILURE() << "accepted 'fingertips'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fingertips'"), std::string::npos) << e.what();
  }
}

// The slow reference: every one of the 8 corners of each of the gripper's boxes.
double lowestCornerZ(const Eigen::Isometry3d& T_W_G, const apm::core::GripperModel& gripper) {
  double lowest = INFINITY;
  for (const apm::core::OrientedBox& b : apm::core::gripperBoxes(T_W_G, gripper))
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
      lowest = std::min(lowest, (b.T_W_B * sign.cwiseProduct(b.half_extents_m)).z());
    }
  return lowest;
}

TEST(GraspAdmissibility, TableCheckKeepsEveryGripperCornerAboveTheTable) {
  // The TSDF origin 1 cm above a table at z = 0; 2 mm clearance.
  const double table_limit = apm::core::minGripperZ_W(true, 0.01, 0.002);
  EXPECT_NEAR(table_limit, 0.002, 1e-15);
  EXPECT_EQ(apm::core::minGripperZ_W(false, 0.01, 0.002), -INFINITY);
  GraspFilters f = filters(GraspFilterPoints::Reference);
  f.min_z_W = -1.0;  // only the table check decides here
  // A side grasp 5 cm up clears the table; tilted 60 degrees down, its fingertips dip below it.
  EXPECT_TRUE(graspAdmissible(grasp(0.0, {0.0, 0.0, 0.05}), kWide, f));
  f.min_gripper_z_W = table_limit;
  EXPECT_TRUE(graspAdmissible(grasp(0.0, {0.0, 0.0, 0.05}), kWide, f));
  EXPECT_FALSE(graspAdmissible(grasp(60.0, {0.0, 0.0, 0.015}), kWide, f));
  // Against the corner enumeration, for tilts 0-90 degrees and heights 0-8 cm.
  int admitted = 0, refused = 0;
  for (int deg = 0; deg <= 90; deg += 5)
    for (int mm = 0; mm <= 80; mm += 4) {
      const Eigen::Isometry3d T = grasp(deg, {0.0, 0.0, mm * 1e-3});
      const bool expected = lowestCornerZ(T, f.gripper) > table_limit;
      EXPECT_EQ(graspAdmissible(T, kWide, f), expected) << deg << " deg, " << mm << " mm";
      (expected ? admitted : refused) += 1;
    }
  EXPECT_GT(admitted, 50);
  EXPECT_GT(refused, 50);
}

TEST(GraspAdmissibility, BothDetectorsDefaultToTheReferencePoints) {
  EXPECT_EQ(apm::core::AntipodalGraspDetectorConfig{}.filter_points, GraspFilterPoints::Reference);
  EXPECT_EQ(apm::core::VgnGraspDetectorConfig{}.filter_points, GraspFilterPoints::Reference);
  EXPECT_FALSE(apm::core::AntipodalGraspDetectorConfig{}.table_check);  // the reference: none
  EXPECT_FALSE(apm::core::VgnGraspDetectorConfig{}.table_check);
  EXPECT_EQ(GraspFilters{}.points, GraspFilterPoints::Reference);
}

}  // namespace
