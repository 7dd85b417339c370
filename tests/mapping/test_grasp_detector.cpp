// The antipodal grasp detector on TSDFs of frames rendered by the simulator: a gelatin-box-sized
// box and a can-sized cylinder on a table, seen from robot-like camera heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/core/gripper_model.hpp"
#include "apm/core/look_at.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/core/voxel_filters.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm {
namespace {

constexpr double kTableZ = 0.75;
const Eigen::Vector2d kObjectXY(1.0, 0.5);
const double kCos10 = std::cos(10.0 * std::numbers::pi / 180.0);

// An object standing on the table: its pose (centre, axes), the rendered scene, the rough
// target box (its world AABB grown by 1 cm) and the TSDF placed as the reference does.
struct Scene {
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  core::TriangleMesh mesh_W;
  core::Aabb target_W;
  Eigen::Vector3d tsdf_origin_W;
};

Scene makeScene(const core::TriangleMesh& object_O, double height_m, double yaw_rad,
                bool with_object = true) {
  Scene s;
  s.T_W_O.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.T_W_O.translation() = Eigen::Vector3d(kObjectXY.x(), kObjectXY.y(), kTableZ + 0.5 * height_m);
  Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
  T_table.translation() = Eigen::Vector3d(kObjectXY.x(), kObjectXY.y(), kTableZ);
  s.mesh_W = sim::makePlaneMesh(1.5).transformed(T_table);
  const core::TriangleMesh object_W = object_O.transformed(s.T_W_O);
  if (with_object) s.mesh_W.append(object_W);
  s.target_W.min_m = s.target_W.max_m = object_W.vertices.front().cast<double>();
  for (const auto& v : object_W.vertices) s.target_W.extend(v.cast<double>());
  s.target_W = s.target_W.inflated(Eigen::Vector3d::Constant(0.01));
  s.tsdf_origin_W = core::TsdfVolume::originForTarget(s.T_W_O.translation(), kTableZ);
  return s;
}

// Views around the object from a base-mounted head camera: distance 0.9 m, heights alternating
// 1.15 m and 1.35 m (within the torso's 1.08-1.42 m), starting at azimuth first_rad.
std::vector<Eigen::Isometry3d> ringViews(const Scene& s, int count, double first_rad) {
  std::vector<Eigen::Isometry3d> views;
  const Eigen::Vector3d target = s.T_W_O.translation();
  for (int i = 0; i < count; ++i) {
    const double a = first_rad + 2.0 * std::numbers::pi * i / count;
    const Eigen::Vector3d eye(target.x() + 0.9 * std::cos(a), target.y() + 0.9 * std::sin(a),
                              i % 2 ? 1.15 : 1.35);
    views.push_back(core::lookAtCameraPose(eye, target));
  }
  return views;
}

core::TsdfVolume integrate(const Scene& s, const std::vector<Eigen::Isometry3d>& views) {
  const core::CameraConfig camera;
  sim::DepthRenderer renderer(camera);
  renderer.setScene(s.mesh_W);
  core::TsdfVolume tsdf(core::TsdfVolume::Config{}, s.tsdf_origin_W);
  for (const auto& T_W_C : views) tsdf.integrate(renderer.render(T_W_C), camera.intrinsics, T_W_C);
  return tsdf;
}

std::vector<core::Grasp> timedDetect(const core::AntipodalGraspDetector& detector,
                                     const core::TsdfVolume& tsdf, const core::Aabb& box,
                                     const std::string& name) {
  core::AntipodalGraspDetector::Detail detail;
  double best_ms = 1e9;
  std::vector<core::Grasp> grasps;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    grasps = detector.detect(tsdf, box, &detail);
    const auto t1 = std::chrono::steady_clock::now();
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::cout << "[ detect ] " << name << ": " << best_ms << " ms, contacts " << detail.contacts
            << ", pairs " << detail.pairs << ", evaluated " << detail.pairs_evaluated
            << ", candidates " << detail.candidates << ", grasps " << grasps.size()
            << ", best quality " << (grasps.empty() ? 0.0 : grasps.front().quality) << "\n";
  return grasps;
}

// No occupied voxel centre inside a finger (or the palm) of any grasp; contract invariants.
void expectValidGrasps(const std::vector<core::Grasp>& grasps, const core::TsdfVolume& tsdf,
                       const core::AntipodalGraspDetector::Config& cfg, const core::Aabb& box) {
  // The filtered points: with the reference's, the fingertip (t past the centre along the
  // approach) in the box and the finger base (d - t behind it) above the height limit.
  const bool reference = cfg.filter_points == core::GraspFilterPoints::Reference;
  const double ahead = reference ? cfg.gripper.fingertip_past_centre_m : 0.0;
  const double behind =
      reference ? cfg.gripper.finger_depth_m - cfg.gripper.fingertip_past_centre_m : 0.0;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const core::Grasp& grasp = grasps[g];
    EXPECT_GE(grasp.quality, cfg.quality_threshold);
    EXPECT_LE(grasp.quality, 1.0);
    EXPECT_LE(grasp.width_m, cfg.gripper.max_opening_m);
    const Eigen::Vector3d centre = grasp.T_W_G.translation(), z = grasp.T_W_G.linear().col(2);
    EXPECT_TRUE(box.contains(centre + ahead * z));
    EXPECT_GT((centre - behind * z).z(), tsdf.origin_W().z() + cfg.min_height_above_origin_m);
    EXPECT_NEAR(grasp.T_W_G.linear().determinant(), 1.0, 1e-9);
    EXPECT_LE(grasp.T_W_G.linear().col(2).z(), cfg.max_approach_up_z + 1e-9);  // not from below
    if (g > 0) {
      EXPECT_LE(grasp.quality, grasps[g - 1].quality);
    }
    const auto boxes = core::gripperBoxes(grasp.T_W_G, cfg.gripper);
    int occupied = 0;
    for (int i = 0; i < tsdf.resolution(); ++i)
      for (int j = 0; j < tsdf.resolution(); ++j)
        for (int k = 0; k < tsdf.resolution(); ++k) {
          if (!tsdf.observed(i, j, k) || tsdf.tsdf(i, j, k) >= 0.0f) continue;
          const Eigen::Vector3d c = tsdf.voxelCentre_W(i, j, k);
          for (const auto& b : boxes) occupied += b.contains(c) ? 1 : 0;
        }
    EXPECT_EQ(occupied, 0) << "grasp " << g << " penetrates " << occupied << " occupied voxels";
  }
}

const Eigen::Vector3d kBoxSize(0.05, 0.07, 0.10);  // gelatin/pudding-box-like
constexpr double kBoxYaw = 0.4;

Scene boxScene() { return makeScene(sim::makeBoxMesh(kBoxSize), kBoxSize.z(), kBoxYaw); }

// Grasps across the box's axis a: closing axis within 10 deg of the face normal, width within
// 1 cm of the side, centre within a voxel of the mid-plane.
int graspsAcross(const std::vector<core::Grasp>& grasps, const Scene& s, int axis, double voxel) {
  const Eigen::Vector3d n = s.T_W_O.linear().col(axis);
  int count = 0;
  for (const auto& g : grasps) {
    const double along = std::abs(g.T_W_G.linear().col(1).dot(n));
    const double off_mid = std::abs((g.T_W_G.translation() - s.T_W_O.translation()).dot(n));
    if (along > kCos10 && std::abs(g.width_m - kBoxSize[axis]) < 0.01 && off_mid < voxel) ++count;
  }
  return count;
}

TEST(AntipodalGraspDetector, BoxFromAroundHasGraspsAcrossItsNarrowSidesOnly) {
  const Scene s = boxScene();
  const auto tsdf = integrate(s, ringViews(s, 6, 0.2));
  const core::AntipodalGraspDetector detector;
  const auto grasps = timedDetect(detector, tsdf, s.target_W, "box, 6 views");
  ASSERT_FALSE(grasps.empty());
  EXPECT_GE(grasps.front().quality, 0.9);  // clean antipodal faces score high
  const double voxel = tsdf.voxelSize_m();
  EXPECT_GE(graspsAcross(grasps, s, 0, voxel), 1) << "no grasp across the 5 cm side";
  EXPECT_GE(graspsAcross(grasps, s, 1, voxel), 1) << "no grasp across the 7 cm side";
  const Eigen::Vector3d up = s.T_W_O.linear().col(2);
  for (const auto& g : grasps) {
    // Never across the 10 cm height (beyond the 8 cm opening), and every grasp is a face pair.
    EXPECT_LT(std::abs(g.T_W_G.linear().col(1).dot(up)), std::cos(std::numbers::pi / 4));
    const Eigen::Vector3d y_O = s.T_W_O.linear().transpose() * g.T_W_G.linear().col(1);
    // A projective TSDF at 7.5 mm tilts normals near edges: within 20 deg, none diagonal.
    EXPECT_GT(y_O.cwiseAbs().maxCoeff(), std::cos(20.0 * std::numbers::pi / 180.0))
        << "closing axis off the face normals";
  }
  expectValidGrasps(grasps, tsdf, detector.config(), s.target_W);
}

TEST(AntipodalGraspDetector, CylinderGraspsCloseThroughTheAxis) {
  const double radius = 0.03, height = 0.11;  // a potted-meat / soup-can size
  const Scene s = makeScene(sim::makeCylinderMesh(radius, height, 64), height, 0.0);
  const auto tsdf = integrate(s, ringViews(s, 6, 0.5));
  const core::AntipodalGraspDetector detector;
  const auto grasps = timedDetect(detector, tsdf, s.target_W, "cylinder, 6 views");
  ASSERT_GE(grasps.size(), 3u);
  const Eigen::Vector3d c = s.T_W_O.translation();
  for (const auto& g : grasps) {
    const Eigen::Vector3d y = g.T_W_G.linear().col(1);
    EXPECT_LT(std::abs(y.z()), std::sin(10.0 * std::numbers::pi / 180.0)) << "closing axis not horizontal: quality " << g.quality << ", centre "
        << (g.T_W_G.translation() - c).transpose() << ", width " << g.width_m;
    // The closing line passes the cylinder's axis (horizontal distance within a voxel).
    const Eigen::Vector2d d = (g.T_W_G.translation() - c).head<2>();
    const Eigen::Vector2d y2 = y.head<2>().normalized();
    EXPECT_LT(std::abs(d.x() * y2.y() - d.y() * y2.x()), tsdf.voxelSize_m());
    EXPECT_NEAR(g.width_m, 2.0 * radius, 0.01);
  }
  expectValidGrasps(grasps, tsdf, detector.config(), s.target_W);
}

TEST(AntipodalGraspDetector, EmptyTableHasNoGrasps) {
  const Scene s = makeScene(sim::makeBoxMesh(kBoxSize), kBoxSize.z(), kBoxYaw, /*with_object=*/false);
  const auto tsdf = integrate(s, ringViews(s, 6, 0.2));
  ASSERT_GT(tsdf.observedCount(), 30000u);
  const core::AntipodalGraspDetector detector;
  EXPECT_TRUE(timedDetect(detector, tsdf, s.target_W, "empty table").empty());
  // Also with the table top inside the grid (origin below it) and every filter off.
  core::AntipodalGraspDetector::Config cfg;
  cfg.min_height_above_origin_m = -1.0;
  cfg.reject_top_grasps = false;
  cfg.max_approach_up_z = 1.0;
  Scene low = s;
  low.tsdf_origin_W.z() -= 0.1;
  low.target_W.min_m.z() -= 0.1;
  const auto tsdf_low = integrate(low, ringViews(low, 6, 0.2));
  EXPECT_TRUE(core::AntipodalGraspDetector(cfg).detect(tsdf_low, low.target_W).empty());
}

TEST(AntipodalGraspDetector, SingleViewGivesFewerAndWorseGraspsThanMany) {
  const Scene s = boxScene();
  const core::AntipodalGraspDetector detector;
  const auto many = detector.detect(integrate(s, ringViews(s, 6, 0.2)), s.target_W);
  // One view from 30 deg off the box's 7 x 10 cm face: the back and one side stay unobserved.
  const auto one = timedDetect(detector, integrate(s, ringViews(s, 1, kBoxYaw + 0.5)), s.target_W,
                               "box, 1 view");
  ASSERT_FALSE(many.empty());
  EXPECT_LT(one.size(), many.size());
  EXPECT_LT(one.empty() ? 0.0 : one.front().quality, many.front().quality);
}

TEST(AntipodalGraspDetector, UnobservedSpaceLowersQuality) {
  // Two views of the box: fewer observed faces, so the raw quality volume holds less and lower
  // quality than with six, and no credit for unobserved surface never raises it.
  const Scene s = boxScene();
  const auto tsdf2 = integrate(s, ringViews(s, 2, 0.2));
  const auto tsdf6 = integrate(s, ringViews(s, 6, 0.2));
  core::AntipodalGraspDetector::Detail d2, d6, d2_strict;
  const core::AntipodalGraspDetector detector;
  (void)detector.detect(tsdf2, s.target_W, &d2);
  (void)detector.detect(tsdf6, s.target_W, &d6);
  core::AntipodalGraspDetector::Config strict;
  strict.unobserved_surface_credit = 0.0;
  (void)core::AntipodalGraspDetector(strict).detect(tsdf2, s.target_W, &d2_strict);
  double sum2 = 0.0, sum6 = 0.0, sum2_strict = 0.0;
  for (std::size_t n = 0; n < d2.raw_quality.size(); ++n) {
    sum2 += d2.raw_quality[n];
    sum6 += d6.raw_quality[n];
    sum2_strict += d2_strict.raw_quality[n];
    EXPECT_LE(d2_strict.raw_quality[n], d2.raw_quality[n] + 1e-6f);
  }
  EXPECT_LT(sum2, sum6);
  EXPECT_LE(sum2_strict, sum2);
}

TEST(AntipodalGraspDetector, SameInputSameOutput) {
  const Scene s = boxScene();
  const auto tsdf = integrate(s, ringViews(s, 5, 0.1));
  const core::AntipodalGraspDetector detector;
  const auto a = detector.detect(tsdf, s.target_W);
  const auto b = core::AntipodalGraspDetector().detect(tsdf, s.target_W);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].voxel, b[i].voxel);
    EXPECT_EQ(a[i].quality, b[i].quality);
    EXPECT_EQ(a[i].width_m, b[i].width_m);
    EXPECT_TRUE(a[i].T_W_G.matrix() == b[i].T_W_G.matrix());
  }
}

TEST(AntipodalGraspDetector, FiltersFollowTheReference) {
  const Scene s = boxScene();
  const auto tsdf = integrate(s, ringViews(s, 6, 0.2));
  core::AntipodalGraspDetector::Config cfg;
  cfg.reject_top_grasps = true;
  const auto with_top = core::AntipodalGraspDetector().detect(tsdf, s.target_W);  // the default
  const auto without_top = core::AntipodalGraspDetector(cfg).detect(tsdf, s.target_W);
  const auto steepest = [](const std::vector<core::Grasp>& gs) {
    double z = 0.0;
    for (const auto& g : gs) z = std::min(z, g.T_W_G.linear().col(2).z());
    return z;
  };
  EXPECT_GE(steepest(without_top), -std::sqrt(0.5) - 1e-9);  // reference: R[2,2] >= -sqrt(2)/2
  EXPECT_LT(steepest(with_top), -std::sqrt(0.5));            // top-down grasps exist otherwise
  // A target box that excludes the object yields nothing.
  core::Aabb away = s.target_W;
  away.min_m.x() += 0.5;
  away.max_m.x() += 0.5;
  EXPECT_TRUE(core::AntipodalGraspDetector().detect(tsdf, away).empty());
}

// A low object: a 36 mm high box (a banana's height) lying on the table. Every grasp centre lies
// below the height limit (the TSDF origin 1 cm above the table + 3 cm = 4 cm), so the contact
// centre rule admits none; the reference's finger base rises above the limit once the approach
// tilts down enough (d - t = 3 cm behind the centre: by 2.1 cm at 45 deg). With top grasps
// rejected (ActPerMoMa's 45 deg) that needs the 45 deg approach, which 24 approaches have.
// A low object: a 36 mm thick cylinder lying on the table (a banana's height). Every grasp centre
// lies below the height limit (the TSDF origin 1 cm above the table + 3 cm), so the contact centre
// rule admits none. The reference's finger base, d - t = 3 cm behind the centre, rises above the
// limit once the approach tilts down far enough: by 2.1 cm at 45 deg, just enough for a centre
// at the cylinder's axis. With top grasps rejected (ActPerMoMa's: more than 45 deg down) that
// takes the 45 deg approach, which 24 approaches have and 12 (30 deg steps) do not.
// Not checked here: the open lower finger of such a grasp reaches a few mm below the table top,
// which lies outside the grid (free to the detector).
TEST(AntipodalGraspDetector, LowObjectHasGraspsTiltedDownUnderTheReferencePointsOnly) {
  const double radius = 0.018;
  Eigen::Isometry3d lying = Eigen::Isometry3d::Identity();
  lying.linear() = Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Scene s = makeScene(sim::makeCylinderMesh(radius, 0.12, 64).transformed(lying), 2.0 * radius, kBoxYaw);
  const auto tsdf = integrate(s, ringViews(s, 6, 0.2));
  core::AntipodalGraspDetector::Config cfg;
  const double limit_z = tsdf.origin_W().z() + cfg.min_height_above_origin_m;
  ASSERT_NEAR(limit_z, kTableZ + 0.04, 1e-12);
  ASSERT_EQ(cfg.filter_points, core::GraspFilterPoints::Reference);  // the defaults
  ASSERT_EQ(cfg.approach_count, 24);
  cfg.reject_top_grasps = true;
  cfg.top_grasp_min_down_z = std::cos(std::numbers::pi / 4.0);
  // The lying cylinder's support is thin (its observed faces curve away within a voxel or two):
  // a lower q_th than the default 0.8, so the filters alone decide.
  cfg.quality_threshold = 0.5;
  const auto run = [&](core::GraspFilterPoints points, int approach_count, const std::string& name,
                       core::AntipodalGraspDetector::Detail* detail) {
    core::AntipodalGraspDetector::Config c = cfg;
    c.filter_points = points;
    c.approach_count = approach_count;
    const core::AntipodalGraspDetector detector(c);
    auto grasps = timedDetect(detector, tsdf, s.target_W, name);
    (void)detector.detect(tsdf, s.target_W, detail);
    return grasps;
  };
  core::AntipodalGraspDetector::Detail ref24, ref12, centre12, centre24;
  const auto grasps = run(core::GraspFilterPoints::Reference, 24, "lying cylinder, reference, 24", &ref24);
  ASSERT_GE(grasps.size(), 1u);
  EXPECT_GT(ref24.candidates, 0u);
  const core::GripperModel& gripper = cfg.gripper;
  for (const auto& g : grasps) {
    const Eigen::Vector3d centre = g.T_W_G.translation(), z = g.T_W_G.linear().col(2);
    EXPECT_LT(centre.z(), limit_z);  // the contact centre rule would refuse it
    EXPECT_GT((centre - (gripper.finger_depth_m - gripper.fingertip_past_centre_m) * z).z(), limit_z);
    // Tilted down, at most 45 deg (top grasps rejected), more than 30 deg (the base must rise
    // more than 1.5 cm to clear the limit from the axis).
    EXPECT_GE(z.z(), -std::cos(std::numbers::pi / 4.0));
    EXPECT_LT(z.z(), -0.5);
    EXPECT_NEAR(g.width_m, 2.0 * radius, 0.01);
  }
  expectValidGrasps(grasps, tsdf, cfg, s.target_W);
  // 30 deg steps: no admissible orientation for any pair.
  EXPECT_TRUE(run(core::GraspFilterPoints::Reference, 12, "lying cylinder, reference, 12", &ref12).empty());
  EXPECT_EQ(ref12.pairs, ref24.pairs);
  EXPECT_EQ(ref12.pairs_evaluated, 0u);
  // The contact centre rule: no pair's centre is high enough, whatever the approaches.
  EXPECT_TRUE(run(core::GraspFilterPoints::ContactCentre, 12, "lying cylinder, contact centre, 12", &centre12).empty());
  EXPECT_TRUE(run(core::GraspFilterPoints::ContactCentre, 24, "lying cylinder, contact centre, 24", &centre24).empty());
  EXPECT_EQ(centre12.pairs, 0u);
  EXPECT_EQ(centre24.pairs, 0u);
}

TEST(VoxelFilters, MatchScipyOnAnImpulse) {
  // scipy.ndimage.gaussian_filter(delta, 1.0)[c] = 0.39894228^3 (kernel truncated at 4 sigma,
  // renormalised); maximum_filter(size=3) spreads it to the 3 x 3 x 3 cube.
  const std::array<int, 3> dims = {9, 11, 13};
  std::vector<float> v(9 * 11 * 13, 0.0f);
  const auto at = [&](int i, int j, int k) { return static_cast<std::size_t>((i * 11 + j) * 13 + k); };
  v[at(4, 5, 6)] = 1.0f;
  const std::vector<float> peak = core::maximumFilter(v, dims, 3);
  EXPECT_EQ(peak[at(3, 4, 7)], 1.0f);
  EXPECT_EQ(peak[at(2, 5, 6)], 0.0f);
  core::gaussianSmooth(v, dims, 1.0);
  const double k0 = 1.0 / 2.50662693, k1 = k0 * std::exp(-0.5);  // normalised kernel, 9 taps
  EXPECT_NEAR(v[at(4, 5, 6)], k0 * k0 * k0, 1e-4);
  EXPECT_NEAR(v[at(5, 5, 6)], k1 * k0 * k0, 1e-4);
  double sum = 0.0;
  for (float x : v) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-5);
}

TEST(AntipodalGraspDetector, RejectsBadConfig) {
  core::AntipodalGraspDetector::Config cfg;
  cfg.quality_threshold = 1.5;
  EXPECT_THROW(core::AntipodalGraspDetector{cfg}, std::invalid_argument);
  cfg = {};
  cfg.gripper.finger_depth_m = 0.0;
  EXPECT_THROW(core::AntipodalGraspDetector{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace apm
