// The learnt grasp detector with hand-built networks whose output is known (all weights 0, the
// heads' biases set: constant quality, rotation and width), on the TSDF of a rendered box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "analytic_depth.hpp"
#include "apm/core/vgn_grasp_detector.hpp"
#include "apm/core/vgn_grid.hpp"

namespace {

using apm::core::Aabb;
using apm::core::Grasp;
using apm::core::GripperModel;
using apm::core::TsdfVolume;
using apm::core::VgnGraspDetector;
using apm::core::VgnNetwork;
using apm::core::VgnWeights;

constexpr float kQualityLogit = 3.0f;  // sigmoid: 0.9526, above q_th 0.8

VgnWeights zeroWeights() {
  VgnWeights w;
  for (const auto& layer : apm::core::vgnLayers()) {
    auto& c = w.*layer.member;
    c.weight.assign(layer.weightCount(), 0.0f);
    c.bias.assign(static_cast<std::size_t>(layer.out_channels), 0.0f);
  }
  return w;
}

// Every voxel predicts q = sigmoid(kQualityLogit), the rotation q_xyzw (VGN's component order, any
// scale) and width_voxels.
std::shared_ptr<const VgnNetwork> constantNetwork(const Eigen::Quaterniond& q, float width_voxels) {
  VgnWeights w = zeroWeights();
  w.quality.bias = {kQualityLogit};
  w.rotation.bias = {2.0f * float(q.x()), 2.0f * float(q.y()), 2.0f * float(q.z()), 2.0f * float(q.w())};
  w.width.bias = {width_voxels};
  return std::make_shared<const VgnNetwork>(w);
}

// A 7 x 5 x 10 cm box on the floor, seen from four sides and above; the TSDF placed as the
// reference places it (centred on the box, 1 cm above the floor).
const Aabb kBox{{0.115, 0.125, 0.0}, {0.185, 0.175, 0.10}};

TsdfVolume boxTsdf() {
  apm::test::AnalyticScene scene;
  scene.boxes = {kBox};
  scene.floor = true;
  TsdfVolume tsdf({}, TsdfVolume::originForTarget(kBox.center(), 0.0));
  const auto intrinsics = apm::test::intrinsics320();
  for (int view = 0; view < 4; ++view) {
    const double a = 0.3 + view * std::numbers::pi / 2.0;
    const Eigen::Vector3d eye = kBox.center() + Eigen::Vector3d(0.5 * std::cos(a), 0.5 * std::sin(a), 0.4);
    const Eigen::Isometry3d T_W_C = apm::test::lookAt(eye, kBox.center());
    tsdf.integrate(scene.render(intrinsics, T_W_C), intrinsics, T_W_C);
  }
  return tsdf;
}

const Aabb kTargetBox = kBox.inflated({0.02, 0.02, 0.0});  // the rough box, a little wider

// A side approach tilted down, with four distinct quaternion components.
Eigen::Matrix3d sideApproach() {
  const Eigen::Vector3d z = Eigen::Vector3d(-1.0, 0.3, -0.4).normalized();
  const Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return R;
}

// What the detector must keep of a selected voxel grasp: its grasp frame and the filters. The
// filtered points: VGN's frame origin (the finger base) for the height and that origin +
// finger_depth_m along the approach (the fingertip) for the box, as the reference; or our grasp
// centre for both (ContactCentre).
struct Expected {
  Eigen::Isometry3d T_W_G;
  Eigen::Vector3d height_point, box_point;
  bool admissible;
};
Expected expectedGrasp(const apm::core::VgnVoxelGrasp& v, const TsdfVolume& tsdf,
                       const apm::core::VgnGraspDetectorConfig& c, const Aabb& box) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = v.rotation.cast<double>().toRotationMatrix();
  const Eigen::Vector3d z = T.linear().col(2);
  const Eigen::Vector3d base = tsdf.origin_W() + tsdf.voxelSize_m() * v.voxel.cast<double>();
  const double offset = c.gripper.finger_depth_m - c.gripper.fingertip_past_centre_m;
  T.translation() = base + offset * z;
  const bool reference = c.filter_points == apm::core::GraspFilterPoints::Reference;
  const Eigen::Vector3d centre = T.translation();
  const Eigen::Vector3d tip = base + c.gripper.finger_depth_m * z;
  const Eigen::Vector3d height_point = reference ? base : centre;
  const Eigen::Vector3d box_point = reference ? tip : centre;
  const double zz = T.linear()(2, 2);
  const bool ok = box.contains(box_point) &&
                  height_point.z() > tsdf.origin_W().z() + c.min_height_above_origin_m &&
                  zz <= c.max_approach_up_z && !(c.reject_top_grasps && zz < -c.top_grasp_min_down_z);
  return {T, height_point, box_point, ok};
}

// In VGN's surface band: not observed inside, at most 2 six-neighbour steps from observed free
// space in the truncation band (0.5 < grid value).
bool inSurfaceBand(const std::vector<float>& grid, const Eigen::Vector3i& v) {
  const auto at = [&](int i, int j, int k) { return grid[(std::size_t(i) * 40 + j) * 40 + k]; };
  const float here = at(v.x(), v.y(), v.z());
  if (here > 1e-3f && here < 0.5f) return false;
  for (int di = -2; di <= 2; ++di)
    for (int dj = -2; dj <= 2; ++dj)
      for (int dk = -2; dk <= 2; ++dk) {
        const Eigen::Vector3i n = v + Eigen::Vector3i(di, dj, dk);
        if (std::abs(di) + std::abs(dj) + std::abs(dk) > 2 || (n.array() < 0).any() || (n.array() > 39).any())
          continue;
        if (at(n.x(), n.y(), n.z()) > 0.5f) return true;
      }
  return false;
}

TEST(VgnFingerBaseToGrasp, MovesTheOriginAlongApproachByDepthLessFingertipReach) {
  GripperModel gripper;
  gripper.finger_depth_m = 0.06;
  gripper.fingertip_past_centre_m = 0.015;
  Eigen::Isometry3d T_W_vgn = Eigen::Isometry3d::Identity();
  T_W_vgn.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.2, -0.5, 0.8).normalized()).toRotationMatrix();
  T_W_vgn.translation() = Eigen::Vector3d(0.4, -1.2, 0.7);
  const Eigen::Isometry3d T_W_G = apm::core::vgnFingerBaseToGrasp(T_W_vgn, gripper);
  EXPECT_TRUE(T_W_G.linear().isApprox(T_W_vgn.linear(), 1e-15));
  const Eigen::Vector3d expected = T_W_vgn.translation() + 0.045 * T_W_vgn.linear().col(2);
  EXPECT_LT((T_W_G.translation() - expected).norm(), 1e-12);
  // VGN's default gripper: 5 cm fingers reaching 2 cm past the contacts.
  const Eigen::Isometry3d T_default = apm::core::vgnFingerBaseToGrasp(T_W_vgn, GripperModel{});
  EXPECT_NEAR((T_default.translation() - T_W_vgn.translation()).norm(), 0.03, 1e-12);
  EXPECT_NEAR((T_default.translation() - T_W_vgn.translation()).dot(T_W_vgn.linear().col(2)), 0.03, 1e-12);
}

TEST(VgnGraspDetector, ConstantNetworkGivesItsPoseWidthAndQualityInTheSurfaceBand) {
  const Eigen::Matrix3d R = sideApproach();
  const Eigen::Quaterniond q(R);
  // The test tells VGN's (x, y, z, w) order from Eigen's (w, x, y, z): a w/x swap is another pose.
  const Eigen::Quaterniond swapped(q.x(), q.w(), q.y(), q.z());
  ASSERT_GT((swapped.toRotationMatrix() - R).norm(), 0.1);
  ASSERT_LE(R(2, 2), 0.0);
  ASSERT_GT(R(2, 2), -0.7071);

  const TsdfVolume tsdf = boxTsdf();
  VgnGraspDetector::Config after;  // the reference's order: select() sees every voxel
  after.filter_before_selection = false;
  const VgnGraspDetector detector(constantNetwork(q, 5.0f), after);
  const auto& cfg = detector.config();
  VgnGraspDetector::Detail detail;
  const std::vector<Grasp> grasps = detector.detect(tsdf, kTargetBox, &detail);

  EXPECT_EQ(detail.grid, apm::core::vgnGrid(tsdf));
  ASSERT_FALSE(detail.selected.empty());
  std::vector<const apm::core::VgnVoxelGrasp*> kept;
  int too_low = 0, outside = 0;
  for (const auto& v : detail.selected) {
    EXPECT_TRUE(inSurfaceBand(detail.grid, v.voxel)) << v.voxel.transpose();
    const Expected e = expectedGrasp(v, tsdf, cfg, kTargetBox);
    if (e.admissible) kept.push_back(&v);
    too_low += e.height_point.z() <= tsdf.origin_W().z() + cfg.min_height_above_origin_m;
    outside += !kTargetBox.contains(e.box_point);
  }
  EXPECT_GT(too_low, 0);  // near the floor: the height filter has work
  EXPECT_GT(outside, 0);  // the band reaches beyond the target box

  // Exactly the admissible selected grasps, in voxel order (the quality is the same everywhere).
  ASSERT_EQ(grasps.size(), kept.size());
  ASSERT_FALSE(grasps.empty());
  const double quality = 1.0 / (1.0 + std::exp(-double(kQualityLogit)));
  for (std::size_t n = 0; n < grasps.size(); ++n) {
    const Grasp& g = grasps[n];
    EXPECT_EQ(g.voxel, kept[n]->voxel);
    EXPECT_LT((g.T_W_G.linear() - R).norm(), 1e-6);
    const Expected e = expectedGrasp(*kept[n], tsdf, cfg, kTargetBox);
    EXPECT_LT((g.T_W_G.translation() - e.T_W_G.translation()).norm(), 1e-12);
    const Eigen::Vector3d base = tsdf.origin_W() + tsdf.voxelSize_m() * g.voxel.cast<double>();
    EXPECT_NEAR((g.T_W_G.translation() - base).dot(R.col(2)), 0.03, 1e-6);
    EXPECT_NEAR(g.width_m, 5.0 * 0.0075, 1e-9);
    EXPECT_NEAR(g.quality, quality, 1e-6);
    EXPECT_TRUE(kTargetBox.contains(e.box_point));
    if (n > 0) {
      const Eigen::Vector3i& prev = grasps[n - 1].voxel;
      EXPECT_LT(tsdf.index(prev.x(), prev.y(), prev.z()), tsdf.index(g.voxel.x(), g.voxel.y(), g.voxel.z()));
    }
  }
}

// Both rules keep exactly the selected grasps their points admit; the reference's points keep
// some the contact centre drops (low ones, the side approach tilted down lifts the finger base)
// and the two sets differ.
TEST(VgnGraspDetector, FilterPointsDecideWhichPointsTheFiltersTest) {
  const TsdfVolume tsdf = boxTsdf();
  const auto net = constantNetwork(Eigen::Quaterniond(sideApproach()), 5.0f);
  std::vector<std::vector<Eigen::Vector3i>> kept_by_rule;
  for (const auto points : {apm::core::GraspFilterPoints::Reference, apm::core::GraspFilterPoints::ContactCentre}) {
    VgnGraspDetector::Config cfg;
    cfg.filter_before_selection = false;  // select() sees the same voxels under both rules
    cfg.filter_points = points;
    const VgnGraspDetector detector(net, cfg);
    VgnGraspDetector::Detail detail;
    const std::vector<Grasp> grasps = detector.detect(tsdf, kTargetBox, &detail);
    std::vector<Eigen::Vector3i> expected;
    for (const auto& v : detail.selected)
      if (expectedGrasp(v, tsdf, cfg, kTargetBox).admissible) expected.push_back(v.voxel);
    ASSERT_FALSE(expected.empty());
    ASSERT_EQ(grasps.size(), expected.size());
    for (std::size_t n = 0; n < grasps.size(); ++n) EXPECT_EQ(grasps[n].voxel, expected[n]);
    kept_by_rule.push_back(expected);
  }
  const auto has = [](const std::vector<Eigen::Vector3i>& vs, const Eigen::Vector3i& v) {
    return std::find(vs.begin(), vs.end(), v) != vs.end();
  };
  int reference_only = 0;
  for (const auto& v : kept_by_rule[0]) reference_only += !has(kept_by_rule[1], v);
  EXPECT_GT(reference_only, 0);
  EXPECT_NE(kept_by_rule[0], kept_by_rule[1]);
}

TEST(VgnGraspDetector, TighterTargetBoxGivesTheSubsetInsideIt) {
  const TsdfVolume tsdf = boxTsdf();
  VgnGraspDetector::Config after;
  after.filter_before_selection = false;
  const VgnGraspDetector detector(constantNetwork(Eigen::Quaterniond(sideApproach()), 5.0f), after);
  const std::vector<Grasp> all = detector.detect(tsdf, kTargetBox);
  const Aabb upper{{kBox.min_m.x(), kBox.min_m.y(), 0.06}, kBox.max_m};
  const std::vector<Grasp> tight = detector.detect(tsdf, upper);
  std::vector<Eigen::Vector3i> expected;
  for (const Grasp& g : all)
    if (upper.contains(apm::core::fingertip_W(g.T_W_G, detector.config().gripper)))
      expected.push_back(g.voxel);
  ASSERT_FALSE(expected.empty());
  EXPECT_LT(expected.size(), all.size());
  ASSERT_EQ(tight.size(), expected.size());
  for (std::size_t n = 0; n < tight.size(); ++n) EXPECT_EQ(tight[n].voxel, expected[n]);
}

TEST(VgnGraspDetector, WidthIsClampedToTheGrippersMaximum) {
  VgnGraspDetector::Config cfg;
  cfg.gripper.max_opening_m = 0.05;  // max width 0.046 m
  const VgnGraspDetector detector(constantNetwork(Eigen::Quaterniond(sideApproach()), 8.0f), cfg);
  const std::vector<Grasp> grasps = detector.detect(boxTsdf(), kTargetBox);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& g : grasps) EXPECT_DOUBLE_EQ(g.width_m, 0.046);  // 8 voxels = 0.06 m
}

TEST(VgnGraspDetector, TopGraspsAreDroppedOnlyWhenAsked) {
  // 180 deg about x: the approach points straight down.
  const Eigen::Quaterniond down(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  const TsdfVolume tsdf = boxTsdf();
  VgnGraspDetector::Config cfg;
  cfg.filter_before_selection = false;  // so that select() sees the same voxels both times
  VgnGraspDetector::Detail kept_detail, dropped_detail;
  const std::vector<Grasp> kept = VgnGraspDetector(constantNetwork(down, 5.0f), cfg).detect(tsdf, kTargetBox, &kept_detail);
  ASSERT_FALSE(kept.empty());
  for (const Grasp& g : kept) EXPECT_NEAR(g.T_W_G.linear()(2, 2), -1.0, 1e-6);
  cfg.reject_top_grasps = true;
  const std::vector<Grasp> dropped =
      VgnGraspDetector(constantNetwork(down, 5.0f), cfg).detect(tsdf, kTargetBox, &dropped_detail);
  EXPECT_TRUE(dropped.empty());
  EXPECT_EQ(dropped_detail.selected.size(), kept_detail.selected.size());
}

TEST(VgnGraspDetector, ApproachesFromBelowAreDropped) {
  const Eigen::Quaterniond up = Eigen::Quaterniond::Identity();  // z = approach = world up
  const TsdfVolume tsdf = boxTsdf();
  EXPECT_TRUE(VgnGraspDetector(constantNetwork(up, 5.0f)).detect(tsdf, kTargetBox).empty());
  VgnGraspDetector::Config cfg;
  cfg.max_approach_up_z = 1.0;
  EXPECT_FALSE(VgnGraspDetector(constantNetwork(up, 5.0f), cfg).detect(tsdf, kTargetBox).empty());
}

TEST(VgnGraspDetector, RejectsAWrongGridANullNetworkAndBadConfigsByName) {
  const auto net = constantNetwork(Eigen::Quaterniond::Identity(), 5.0f);
  const VgnGraspDetector detector(net);
  TsdfVolume::Config small;
  small.resolution = 20;
  try {
    (void)detector.detect(TsdfVolume(small), kTargetBox);
    ADD_FAILURE() << "a 20^3 volume was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution must be 40"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VgnGraspDetector(nullptr), std::invalid_argument);

  const auto message = [&](const VgnGraspDetector::Config& c) {
    try {
      VgnGraspDetector d(net, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(VgnGraspDetector::Config{}.validate(), "");
  VgnGraspDetector::Config c;
  c.postprocess.quality_threshold = 0.0;
  EXPECT_NE(message(c).find("postprocess.quality_threshold"), std::string::npos) << message(c);
  c = {};
  c.gripper.finger_depth_m = -0.05;
  EXPECT_NE(message(c).find("gripper.finger_depth_m"), std::string::npos) << message(c);
  c = {};
  c.min_height_above_origin_m = NAN;
  EXPECT_NE(message(c).find("min_height_above_origin_m"), std::string::npos) << message(c);
  c = {};
  c.max_approach_up_z = 1.5;
  EXPECT_NE(message(c).find("max_approach_up_z"), std::string::npos) << message(c);
  c = {};
  c.top_grasp_min_down_z = -0.1;
  EXPECT_NE(message(c).find("top_grasp_min_down_z"), std::string::npos) << message(c);
}

// Seeded random weights: qualities differ from voxel to voxel.
VgnWeights seededWeights(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.05f);
  VgnWeights w = zeroWeights();
  for (const auto& layer : apm::core::vgnLayers()) {
    auto& c = w.*layer.member;
    for (float& v : c.weight) v = n(rng);
    for (float& v : c.bias) v = n(rng);
  }
  return w;
}

TEST(VgnGraspDetector, DeterministicAndSortedByQualityThenVoxel) {
  const TsdfVolume tsdf = boxTsdf();
  VgnGraspDetector::Config cfg;
  cfg.postprocess.quality_threshold = 0.01;  // random weights: let all through
  cfg.postprocess.min_width_voxels = -1e9;
  cfg.postprocess.nms_window_voxels = 1;     // every voxel is its own maximum
  cfg.max_approach_up_z = 1.0;
  const VgnWeights w = seededWeights(7);
  VgnNetwork::Config threads;
  threads.num_threads = 2;
  const VgnGraspDetector one(std::make_shared<const VgnNetwork>(w), cfg);
  const VgnGraspDetector two(std::make_shared<const VgnNetwork>(w, threads), cfg);
  const std::vector<Grasp> a = one.detect(tsdf, kTargetBox);
  const std::vector<Grasp> b = one.detect(tsdf, kTargetBox);
  const std::vector<Grasp> c = two.detect(tsdf, kTargetBox);
  ASSERT_GT(a.size(), 1u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  bool qualities_differ = false;
  for (std::size_t n = 0; n < a.size(); ++n) {
    for (const auto* other : {&b, &c}) {
      EXPECT_EQ(a[n].T_W_G.matrix(), (*other)[n].T_W_G.matrix());
      EXPECT_EQ(a[n].quality, (*other)[n].quality);
      EXPECT_EQ(a[n].width_m, (*other)[n].width_m);
      EXPECT_EQ(a[n].voxel, (*other)[n].voxel);
    }
    if (n == 0) continue;
    const Grasp& p = a[n - 1];
    EXPECT_GE(p.quality, a[n].quality);
    qualities_differ |= p.quality != a[n].quality;
    if (p.quality == a[n].quality) {
      EXPECT_LT(tsdf.index(p.voxel.x(), p.voxel.y(), p.voxel.z()),
                tsdf.index(a[n].voxel.x(), a[n].voxel.y(), a[n].voxel.z()));
    }
  }
  EXPECT_TRUE(qualities_differ);
}

// Filtering before the NMS only removes inadmissible voxels, so every grasp the reference's order
// returns is still a local maximum (its window's maximum can only fall), and more survive where
// an inadmissible neighbour would have suppressed them. Seeded weights: qualities and rotations
// vary from voxel to voxel, so top grasps (rejected here) sit beside side grasps. Under both
// filter points (with the reference's, this network's selected grasps all fail the filters in
// the reference's order: the inclusion is tested on the contact centre's).
TEST(VgnGraspDetector, FilteringBeforeSelectionKeepsTheReferencesGraspsAndAddsAdmissibleOnes) {
  const TsdfVolume tsdf = boxTsdf();
  const auto net = std::make_shared<const VgnNetwork>(seededWeights(7));
  const Aabb upper{{kBox.min_m.x(), kBox.min_m.y(), 0.06}, kBox.max_m};
  std::size_t reference_grasps = 0;
  for (const auto points : {apm::core::GraspFilterPoints::Reference, apm::core::GraspFilterPoints::ContactCentre}) {
    VgnGraspDetector::Config before_cfg;
    before_cfg.postprocess.quality_threshold = 0.01;  // random weights: let all through
    before_cfg.postprocess.min_width_voxels = -1e9;
    before_cfg.max_approach_up_z = 1.0;
    before_cfg.reject_top_grasps = true;
    before_cfg.filter_points = points;
    VgnGraspDetector::Config after_cfg = before_cfg;
    after_cfg.filter_before_selection = false;
    const VgnGraspDetector before_detector(net, before_cfg), after_detector(net, after_cfg);
    for (const Aabb& box : {kTargetBox, upper}) {
      VgnGraspDetector::Detail detail;
      const std::vector<Grasp> before = before_detector.detect(tsdf, box, &detail);
      const std::vector<Grasp> reference = after_detector.detect(tsdf, box);
      reference_grasps += reference.size();
      for (const auto& v : detail.selected)
        EXPECT_TRUE(expectedGrasp(v, tsdf, before_cfg, box).admissible) << v.voxel.transpose();
      EXPECT_EQ(before.size(), detail.selected.size());
      for (const Grasp& g : reference)
        EXPECT_TRUE(std::any_of(before.begin(), before.end(),
                                [&](const Grasp& b) { return b.voxel == g.voxel; }))
            << g.voxel.transpose();
      EXPECT_GT(before.size(), reference.size());
    }
  }
  EXPECT_GT(reference_grasps, 0u);  // the inclusion above was tested on something
}

}  // namespace
