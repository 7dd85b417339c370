#pragma once
// What the episode tests share: the robot model and a quick reachability map (coarse bins, a fixed
// sample count, no time-budgeted IK filling, so it is the same map on every machine).
#include <memory>

#include <gtest/gtest.h>

#include "apm/experiments/episode_runner.hpp"
#include "apm/robot/reachability_builder.hpp"
#include "apm/robot/tiago_model.hpp"

namespace apm::experiments::test {

inline std::shared_ptr<const robot::TiagoModel> model() {
  static const auto loaded = robot::TiagoModel::load();
  EXPECT_TRUE(loaded.ok()) << loaded.error;
  return loaded.model;
}

// The reference ranges on 0.1 m / pi/4 bins.
inline robot::ReachabilityGridSpec coarseGrid(robot::Arm arm) {
  robot::ReachabilityGridSpec g;
  g.position_resolution_m = 0.1;
  g.position_bins = {24, 20, 25};
  g.angle_bins = {8, 4, 8};
  if (arm == robot::Arm::Right) g.min_m.y() = -(g.min_m.y() + 20 * 0.1);
  return g;
}

inline std::shared_ptr<const robot::ReachabilityMap> quickMap() {
  static const auto map = [] {
    robot::ReachabilityBuildConfig config;
    config.left_grid = coarseGrid(robot::Arm::Left);
    config.right_grid = coarseGrid(robot::Arm::Right);
    config.seed = 11;
    config.max_samples_per_arm = 2'000'000;
    config.sampling_budget_s_per_arm = 600.0;  // never reached: the sample count decides
    config.ik_fill_budget_s_per_arm = 0.0;
    auto built = robot::buildReachabilityMap(*model(), config);
    EXPECT_TRUE(built.ok()) << built.error;
    return std::make_shared<const robot::ReachabilityMap>(std::move(built.map));
  }();
  return map;
}

inline const EpisodeRunner& runner() {
  static const EpisodeRunner r(model(), quickMap());
  return r;
}

}  // namespace apm::experiments::test
