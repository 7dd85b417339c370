#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "apm/core/information_gain.hpp"
#include "apm/core/look_at.hpp"

namespace apm::core {
namespace {

// Hand-built grids: default 0.3 m cube, 40^3 voxels of 7.5 mm, origin at the world origin, so
// voxel i spans x in [0.0075 i, 0.0075 (i + 1)). nullopt = unobserved.
using VoxelFn = std::function<std::optional<float>(int i, int j, int k)>;

TsdfVolume makeVolume(const VoxelFn& fn) {
  TsdfVolume vol;
  std::vector<float> tsdf(vol.voxelCount(), 0.0f), weight(vol.voxelCount(), 0.0f);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k)
        if (const auto s = fn(i, j, k)) {
          tsdf[vol.index(i, j, k)] = *s;
          weight[vol.index(i, j, k)] = 1.0f;
        }
  vol.setData(std::move(tsdf), std::move(weight));
  return vol;
}

// An observed object face across the whole grid, seen from -x: far free space (i < 7), the
// positive band in front of the surface (7..9), the negative band behind it (10..12, x in
// [0.075, 0.0975)), and an unobserved block behind (i >= 13).
std::optional<float> slab(int i, int, int) {
  if (i < 7) return 1.0f;
  if (i < 10) return 0.3f;
  if (i < 13) return -0.5f;
  return std::nullopt;
}

// Wide-angle camera so that a close view still sees the whole box.
CameraIntrinsics wideCamera() {
  CameraIntrinsics in;
  in.fx_px = in.fy_px = 100.0;
  return in;
}

// Dense rays and samples: every voxel a ray pattern passes through is sampled, so the expected
// sets below are geometric (whole voxel layers) and can be enumerated by hand.
InformationGainConfig dense() {
  InformationGainConfig c;
  c.pixel_step_px = 0.5;
  c.march_step_voxels = 0.1;
  return c;
}

Aabb box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

// Just behind the grid (x = 0.3), looking along -x; coordinates off the voxel lattice.
const Eigen::Vector3d kRearEye(0.3213, 0.1517, 0.1489);
Eigen::Isometry3d rearView(const Eigen::Vector3d& eye = kRearEye) {
  return lookAtCameraPose(eye, eye - Eigen::Vector3d::UnitX());
}
Eigen::Isometry3d frontView() {
  const Eigen::Vector3d eye(-0.4013, 0.1517, 0.1489);
  return lookAtCameraPose(eye, eye + Eigen::Vector3d::UnitX());
}

TEST(InformationGain, ViewFromBehindAnUnobservedBlockCountsTheRearBandInTheWidenedBox) {
  const TsdfVolume vol = makeVolume(slab);
  // Widened: x [0.01, 0.29] (band inside), y [0.06, 0.24] -> voxel centres j = 8..31 (24),
  // z [0.0, 0.3] -> every k (40). The view's ray cone at the band's depth is wider than that.
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  const RearSideInformationGain ig(vol, target, dense());
  EXPECT_EQ(ig.countableVoxels(), 3 * 24 * 40);
  EXPECT_EQ(ig.gain(rearView(), wideCamera()), 3 * 24 * 40);
}

TEST(InformationGain, HeadOnViewOfTheObservedFaceGainsNothing) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  // Rays cross far free space (reads -1), reach the positive band and are cut before the
  // negative band: what lies behind the seen face stays hidden.
  EXPECT_EQ(rearSideInformationGain(vol, target, frontView(), wideCamera(), dense()), 0);
  InformationGainConfig raw = dense();
  raw.observed_band_limit = 2.0;  // free space stays positive: cut on entering the grid
  EXPECT_EQ(rearSideInformationGain(vol, target, frontView(), wideCamera(), raw), 0);
}

TEST(InformationGain, VoxelsOutsideTheWidenedBoxAreNotCounted) {
  const TsdfVolume vol = makeVolume(slab);
  // A box whose widened version covers the grid: the whole band (3 x 40 x 40) counts.
  EXPECT_EQ(rearSideInformationGain(vol, box(0.05, -0.05, -0.05, 0.25, 0.35, 0.35), rearView(),
                                    wideCamera(), dense()),
            3 * 40 * 40);
  // z margin: box z [0.2, 0.25] widened to [0.1, 0.35] -> k = 13..39 (27); y as above (24).
  // Box reaching x = 0.30 and camera at its centre height, so the cone covers the grid.
  const Aabb high = box(0.05, 0.10, 0.20, 0.30, 0.20, 0.25);
  EXPECT_EQ(rearSideInformationGain(vol, high, rearView({0.3213, 0.1517, 0.2251}), wideCamera(),
                                    dense()),
            3 * 24 * 27);
  // Zero margins: the box itself, x [0.05, 0.25], y [0.1, 0.2] -> j = 13..26 (14),
  // z [0.1, 0.2] -> k = 13..26 (14).
  InformationGainConfig tight = dense();
  tight.box_margin_m.setZero();
  EXPECT_EQ(rearSideInformationGain(vol, box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20), rearView(),
                                    wideCamera(), tight),
            3 * 14 * 14);
}

TEST(InformationGain, ObservedFreeSpaceReadsAsUnknownLikeTheReferenceGrid) {
  // The rear side (i >= 30) observed as far free space (tsdf 1): with the reference's grid
  // (|tsdf| >= 0.98 reads -1) rays pass it; with raw values they are cut entering the grid.
  const TsdfVolume vol = makeVolume([](int i, int j, int k) -> std::optional<float> {
    if (i >= 30) return 1.0f;
    return slab(i, j, k);
  });
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  EXPECT_EQ(rearSideInformationGain(vol, target, rearView(), wideCamera(), dense()), 3 * 24 * 40);
  InformationGainConfig raw = dense();
  raw.observed_band_limit = 2.0;
  EXPECT_EQ(rearSideInformationGain(vol, target, rearView(), wideCamera(), raw), 0);
}

TEST(InformationGain, CountsUniqueVoxelsAndCutsAtTheFirstSignFlip) {
  const Aabb target = box(0.05, 0.05, 0.05, 0.25, 0.25, 0.25);
  // One band voxel in unknown space: hundreds of rays pass through it, it counts once.
  const TsdfVolume one = makeVolume([](int i, int j, int k) -> std::optional<float> {
    if (i == 20 && j == 20 && k == 20) return -0.5f;
    return std::nullopt;
  });
  EXPECT_EQ(rearSideInformationGain(one, target, rearView(), wideCamera(), dense()), 1);

  // Two band voxels one behind the other: unknown space between them does not cut the ray.
  const TsdfVolume two = makeVolume([](int i, int j, int k) -> std::optional<float> {
    if ((i == 20 || i == 15) && j == 20 && k == 20) return -0.5f;
    return std::nullopt;
  });
  EXPECT_EQ(rearSideInformationGain(two, target, rearView(), wideCamera(), dense()), 2);

  // A positive layer (i = 17) between them: rays are cut there, the far voxel stays hidden.
  const TsdfVolume cut = makeVolume([](int i, int j, int k) -> std::optional<float> {
    if ((i == 20 || i == 15) && j == 20 && k == 20) return -0.5f;
    if (i == 17) return 0.3f;
    return std::nullopt;
  });
  EXPECT_EQ(rearSideInformationGain(cut, target, rearView(), wideCamera(), dense()), 1);
}

TEST(InformationGain, ViewsThatDoNotSeeTheBoxGainNothing) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  const RearSideInformationGain ig(vol, target, dense());
  // Looking away (the box is behind the camera).
  EXPECT_EQ(ig.gain(lookAtCameraPose(kRearEye, kRearEye + Eigen::Vector3d::UnitX()), wideCamera()),
            0);
  // Box entirely in front but 68-72 deg off the optical axis (the half field of view is 58 deg).
  EXPECT_EQ(ig.gain(lookAtCameraPose({3.0, -1.0, 0.15}, {3.0, 1.0, 0.15}), wideCamera()), 0);
  // Box straddling the image plane, entirely beside the field of view (clipped at the plane).
  EXPECT_EQ(ig.gain(lookAtCameraPose({3.0, 0.15, 0.15}, {3.0, 2.15, 0.15}), wideCamera()), 0);
}

TEST(InformationGain, FullyObservedFreeGridGainsNothing) {
  for (const float value : {1.0f, 0.5f}) {
    const TsdfVolume vol = makeVolume([value](int, int, int) { return value; });
    const RearSideInformationGain ig(vol, box(0.05, 0.05, 0.05, 0.25, 0.25, 0.25), dense());
    EXPECT_EQ(ig.countableVoxels(), 0);
    EXPECT_EQ(ig.gain(rearView(), wideCamera()), 0);
    EXPECT_EQ(ig.gain(frontView(), wideCamera()), 0);
  }
}

TEST(InformationGain, ReferenceDefaultsGiveAPlausibleSparserCount) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  // A view from 1 m with the reference camera: its sqrt(3)-voxel samples and ~0.8 px ray
  // spacing skip some of the voxels the dense pattern reaches, never add any.
  const Eigen::Vector3d eye(1.2913, 0.1517, 0.1489);
  const std::int64_t n = rearSideInformationGain(vol, target, rearView(eye), CameraIntrinsics{});
  const std::int64_t all =
      rearSideInformationGain(vol, target, rearView(eye), CameraIntrinsics{}, dense());
  EXPECT_GT(n, all / 2);
  EXPECT_LE(n, all);
}

TEST(InformationGain, BatchEqualsSingleViewsForAnyThreadCount) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  std::vector<Eigen::Isometry3d> views;
  for (int a = 0; a < 12; ++a) {
    const double phi = a * 0.5236;
    const Eigen::Vector3d centre(0.15, 0.15, 0.15);
    views.push_back(lookAtCameraPose(centre + Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.3), centre));
  }
  const RearSideInformationGain ig(vol, target);
  const auto one = ig.gains(views, CameraIntrinsics{}, 1);
  const auto two = ig.gains(views, CameraIntrinsics{}, 2);
  const auto many = ig.gains(views, CameraIntrinsics{}, 5);
  ASSERT_EQ(one.size(), views.size());
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, many);
  for (std::size_t n = 0; n < views.size(); ++n) EXPECT_EQ(one[n], ig.gain(views[n], CameraIntrinsics{}));
  EXPECT_GT(one[0], 0);   // from +x, the unobserved side
  EXPECT_EQ(one[6], 0);   // from -x, the observed face
  EXPECT_TRUE(ig.gains({}, CameraIntrinsics{}).empty());
}

TEST(InformationGain, PixelStepFollowsTheReferenceRule) {
  const Aabb target = box(0.0, 0.0, 0.0, 0.1, 0.2, 0.2);
  const CameraIntrinsics in;  // fx = fy = 230.5
  const Eigen::Vector2d s = informationGainPixelStep({}, in, 0.0075, target);
  EXPECT_NEAR(s.x(), 230.5 * 0.0075 / (1.9 + 0.3), 1e-12);
  EXPECT_NEAR(s.y(), s.x(), 1e-12);
  InformationGainConfig fixed;
  fixed.pixel_step_px = 2.0;
  EXPECT_EQ(informationGainPixelStep(fixed, in, 0.0075, target), Eigen::Vector2d(2.0, 2.0));
}

TEST(InformationGain, RejectsBadInput) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  for (const auto& edit : std::vector<std::function<void(InformationGainConfig&)>>{
           [](auto& c) { c.pixel_step_px = -1.0; },
           [](auto& c) { c.pixel_step_px = 1e-4; },
           [](auto& c) { c.march_step_voxels = 0.0; },
           [](auto& c) { c.pixel_step_range_m = 0.0; },
           [](auto& c) { c.box_margin_m.x() = -0.01; },
           [](auto& c) { c.ray_end_after_box_m = std::numeric_limits<double>::infinity(); },
           [](auto& c) { c.observed_band_limit = 0.0; },
           [](auto& c) { c.num_threads = 0; }}) {
    InformationGainConfig c;
    edit(c);
    EXPECT_FALSE(c.validate().empty());
    EXPECT_THROW(RearSideInformationGain(vol, target, c), std::invalid_argument);
  }
  EXPECT_THROW(RearSideInformationGain(vol, box(0.2, 0.0, 0.0, 0.1, 0.1, 0.1)),
               std::invalid_argument);
  const RearSideInformationGain ig(vol, target);
  CameraIntrinsics bad;
  bad.fx_px = 0.0;
  EXPECT_THROW((void)ig.gain(rearView(), bad), std::invalid_argument);
  Eigen::Isometry3d nan_pose = rearView();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)ig.gain(nan_pose, CameraIntrinsics{}), std::invalid_argument);
}


TEST(InformationGain, PerViewPixelStepIsTheReferenceRuleAtEachViewsRange) {
  const Aabb target = box(0.0, 0.0, 0.0, 0.1, 0.2, 0.2);  // diagonal 0.3, half height 0.1
  const CameraIntrinsics in;
  EXPECT_EQ(InformationGainConfig{}.pixel_step_rule, PixelStepRule::FixedRange);
  InformationGainConfig per;
  per.pixel_step_rule = PixelStepRule::PerView;
  const Eigen::Vector3d c = target.center();
  // On the reference's sphere (radius min_z_dist + half height) the reference's step.
  const Eigen::Vector2d at_sphere =
      informationGainPixelStep(per, in, 0.0075, target, c + Eigen::Vector3d(0.0, 2.0, 0.0));
  EXPECT_NEAR(at_sphere.x(), informationGainPixelStep({}, in, 0.0075, target).x(), 1e-12);
  // Nearer: one voxel at that view's range; the view-independent overload stays the reference's.
  const Eigen::Vector2d near =
      informationGainPixelStep(per, in, 0.0075, target, c + Eigen::Vector3d(0.6, 0.0, 0.8));
  EXPECT_NEAR(near.x(), 230.5 * 0.0075 / (0.9 + 0.3), 1e-12);
  EXPECT_NEAR(near.y(), near.x(), 1e-12);
  EXPECT_NEAR(informationGainPixelStep(per, in, 0.0075, target).x(), 230.5 * 0.0075 / 2.2, 1e-12);
  // Inside the box: D floored at one voxel.
  EXPECT_NEAR(informationGainPixelStep(per, in, 0.0075, target, c).x(),
              230.5 * 0.0075 / (0.0075 + 0.3), 1e-12);
  // A fixed step wins over both rules.
  per.pixel_step_px = 2.0;
  EXPECT_EQ(informationGainPixelStep(per, in, 0.0075, target, c), Eigen::Vector2d(2.0, 2.0));
  InformationGainConfig bad;
  bad.pixel_step_rule = static_cast<PixelStepRule>(7);
  EXPECT_FALSE(bad.validate().empty());
}

TEST(InformationGain, PerViewPixelStepCountsMatchTheReferenceAtItsRangeAndThinOutNearer) {
  const TsdfVolume vol = makeVolume(slab);
  const Aabb target = box(0.05, 0.10, 0.10, 0.25, 0.20, 0.20);
  InformationGainConfig per;
  per.pixel_step_rule = PixelStepRule::PerView;
  const RearSideInformationGain ig_fixed(vol, target);
  const RearSideInformationGain ig_per(vol, target, per);
  // From +x (the unobserved side) at the reference's range: the same step, the same count.
  const Eigen::Vector3d c = target.center();
  const Eigen::Vector3d far_eye = c + Eigen::Vector3d(1.9 + 0.05, 0.0, 0.0);
  EXPECT_EQ(ig_per.gain(rearView(far_eye), CameraIntrinsics{}),
            ig_fixed.gain(rearView(far_eye), CameraIntrinsics{}));
  // From 0.8 m: fewer rays, a count between half the reference's and the reference's (the fixed
  // rule spaces these rays a third of a voxel apart and samples voxels many times over).
  const Eigen::Vector3d near_eye = c + Eigen::Vector3d(0.8, 0.0, 0.0);
  const std::int64_t a = ig_fixed.gain(rearView(near_eye), CameraIntrinsics{});
  const std::int64_t b = ig_per.gain(rearView(near_eye), CameraIntrinsics{});
  EXPECT_GT(a, 0);
  EXPECT_GT(b, a / 2);
  EXPECT_LE(b, a);
}

}  // namespace
}  // namespace apm::core
