// The head camera's views for robot-view training data: where the cameras stand and look, the
// spread of one scene's bearings, the episodes' camera, and the options that select them.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "apm/core/random.hpp"
#include "apm/experiments/vgn_data_cli.hpp"
#include "apm/experiments/vgn_observation.hpp"
#include "apm/experiments/vgn_robot_views.hpp"

namespace apm::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(VgnRobotViews, CamerasStandWhereTheHeadCanAndLookAtTheTarget) {
  const VgnRobotViewConfig config;
  const Eigen::Vector3d top_W(3.0, -1.0, 0.5);
  core::Rng rng(7);
  const auto views = drawRobotViews(config, top_W, 400, rng);
  ASSERT_EQ(views.size(), 400u);
  double min_elevation = 90.0, max_elevation = 0.0;
  for (const Eigen::Isometry3d& T_W_C : views) {
    const Eigen::Vector3d eye = T_W_C.translation();
    EXPECT_GE(eye.z(), config.camera_height_min_m);
    EXPECT_LE(eye.z(), config.camera_height_max_m);
    const double distance = (eye - top_W).head<2>().norm();
    EXPECT_GE(distance, config.distance_min_m - 1e-12);
    EXPECT_LE(distance, config.distance_max_m + 1e-12);
    // The optical axis (camera z) passes within the look-at box around the table's centre.
    const Eigen::Vector3d axis = T_W_C.rotation().col(2);
    const double t = (top_W - eye).dot(axis);
    const Eigen::Vector3d closest = eye + t * axis;
    EXPECT_LT((closest - top_W).head<2>().norm(), 0.1);
    const double elevation = std::asin(-axis.z()) / kDeg;
    min_elevation = std::min(min_elevation, elevation);
    max_elevation = std::max(max_elevation, elevation);
  }
  // The head camera's range as the issue of robot views measures it: about 14-57 degrees.
  EXPECT_GT(min_elevation, 10.0);
  EXPECT_LT(max_elevation, 62.0);
  EXPECT_LT(min_elevation, 20.0);
  EXPECT_GT(max_elevation, 50.0);
}

TEST(VgnRobotViews, OneScenesViewsComeFromOneSide) {
  VgnRobotViewConfig config;
  config.azimuth_spread_max_rad = 30.0 * kDeg;
  const Eigen::Vector3d top_W(0.0, 0.0, 0.5);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    core::Rng rng(seed);
    const auto views = drawRobotViews(config, top_W, 30, rng);
    const Eigen::Vector2d first = views.front().translation().head<2>().normalized();
    for (const Eigen::Isometry3d& T_W_C : views) {
      const double cos_angle = first.dot(T_W_C.translation().head<2>().normalized());
      EXPECT_GT(cos_angle, std::cos(60.0 * kDeg + 1e-9)) << "seed " << seed;
    }
  }
}

TEST(VgnRobotViews, SameSeedSameViewsAndConfigErrorsNameTheField) {
  const VgnRobotViewConfig config;
  core::Rng a(3), b(3);
  const auto va = drawRobotViews(config, Eigen::Vector3d(0, 0, 0.5), 5, a);
  const auto vb = drawRobotViews(config, Eigen::Vector3d(0, 0, 0.5), 5, b);
  for (std::size_t i = 0; i < va.size(); ++i) EXPECT_TRUE(va[i].isApprox(vb[i], 0.0));
  VgnRobotViewConfig bad;
  bad.distance_min_m = 3.0;
  EXPECT_NE(bad.validate().find("distance_min_m"), std::string::npos);
  VgnDataConfig data;
  data.robot_views.camera_height_max_m = 0.5;
  EXPECT_NE(data.validate().find("robot_views: camera_height_min_m"), std::string::npos);
}

TEST(VgnRobotViews, TheOptionSelectsTheEpisodesCameraAndBudget) {
  const auto data = parseVgnDataArgs({"--out", "x", "--scenes", "2", "--views", "robot"});
  ASSERT_TRUE(data);
  EXPECT_EQ(data->data.view_mode, VgnViewMode::Robot);
  EXPECT_EQ(data->data.camera, core::CameraConfig{});
  EXPECT_EQ(data->data.max_views, 30);
  try {
    (void)parseVgnDataArgs({"--out", "x", "--scenes", "2", "--views", "top"});
    FAIL() << "accepted --views top";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--views"), std::string::npos) << e.what();
  }
  // The drawn views in robot mode are the head camera's.
  VgnDataConfig config;
  config.useRobotViews();
  core::Rng rng(1);
  const auto views = drawVgnViewsOfCount(config, Eigen::Vector3d(0, 0, 0.45), 3, rng);
  for (const auto& T_W_C : views) EXPECT_GE(T_W_C.translation().z(), 1.08);
}

}  // namespace
}  // namespace apm::experiments
