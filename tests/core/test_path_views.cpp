#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "apm/core/astar.hpp"
#include "apm/core/base_goals.hpp"
#include "apm/core/path_views.hpp"

namespace apm::core {
namespace {

constexpr double kCell = 0.08;
const Eigen::Vector3d kTarget(2.0, 0.1, 0.85);

// The reference scene: 8 m map at 0.08 m, a 0.8 m table under the target, one box obstacle,
// robot at the origin 2 m from the target.
OccupancyGrid sceneGrid() {
  OccupancyGrid grid(100, 100, kCell, Eigen::Vector2d(-4.0, -4.0), CellState::Free);
  const auto box = [&](double x0, double y0, double x1, double y1) {
    for (int iy = 0; iy < 100; ++iy)
      for (int ix = 0; ix < 100; ++ix) {
        const Eigen::Vector2d c = grid.cellCentre_W(ix, iy);
        if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1)
          grid.set(ix, iy, CellState::Occupied);
      }
  };
  box(1.6, -0.3, 2.4, 0.5);
  box(1.2, 0.9, 1.5, 1.2);
  return grid;
}

std::vector<GridPath> scenePaths() {
  const OccupancyGrid grid = sceneGrid();
  GridAStar astar;
  astar.setGrid(grid);
  std::vector<Eigen::Vector2i> cells;
  for (const BaseGoal& g : sampleBaseGoals(kTarget.head<2>(), GoalMode::Explore, grid))
    if (g.feasible()) cells.push_back(g.cell);
  const GoalPaths out = astar.planToGoals(grid.worldToCell({0.0, 0.0}), cells);
  std::vector<GridPath> paths;
  for (const PathResult& r : out.results)
    if (r.solved()) paths.push_back(r.path);
  return paths;
}

void expectViewsValid(const GridPath& path, const std::vector<PathView>& views,
                      const PathViewConfig& config) {
  ASSERT_FALSE(views.empty());
  const std::size_t n_heights = config.camera_heights_m.size();
  ASSERT_EQ(views.size() % n_heights, 0u);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const PathView& v = views[k];
    // Optical axis through the target, level x axis, a rotation.
    const Eigen::Vector3d p_C = v.T_W_C.inverse() * kTarget;
    EXPECT_NEAR(p_C.x(), 0.0, 1e-9);
    EXPECT_NEAR(p_C.y(), 0.0, 1e-9);
    EXPECT_GT(p_C.z(), 0.0);
    EXPECT_NEAR(v.T_W_C.linear().col(0).z(), 0.0, 1e-12);
    EXPECT_NEAR(v.T_W_C.linear().determinant(), 1.0, 1e-12);
    // Camera at the configured height and offset from a base that faces the target.
    EXPECT_EQ(v.height_index, static_cast<int>(k % n_heights));
    EXPECT_DOUBLE_EQ(v.T_W_C.translation().z(), config.camera_heights_m[k % n_heights]);
    const Eigen::Vector2d base = v.base_W.position();
    EXPECT_TRUE(base.isApprox(path.points_W[static_cast<std::size_t>(v.path_index)]));
    const Eigen::Vector2d heading(std::cos(v.base_W.yaw_rad), std::sin(v.base_W.yaw_rad));
    EXPECT_NEAR(heading.dot((kTarget.head<2>() - base).normalized()), 1.0, 1e-12);
    const Eigen::Vector2d left(-heading.y(), heading.x());
    EXPECT_TRUE(v.T_W_C.translation().head<2>().isApprox(
        base + config.camera_forward_m * heading + config.camera_left_m * left, 1e-12));
    // Distances along the path.
    EXPECT_DOUBLE_EQ(v.path_distance_m, path.distance_m[static_cast<std::size_t>(v.path_index)]);
    EXPECT_DOUBLE_EQ(v.ig_distance_m, std::max(v.path_distance_m, config.min_ig_distance_m));
    EXPECT_EQ(v.position_index, static_cast<int>(k / n_heights));
    if (k > 0) {
      EXPECT_GE(v.path_distance_m, views[k - 1].path_distance_m);
      EXPECT_GE(v.path_index, views[k - 1].path_index);
      if (v.height_index == 0) {
        EXPECT_GT(v.path_index, views[k - 1].path_index);
      }
    }
  }
  EXPECT_EQ(views.back().path_index, static_cast<int>(path.size()) - 1);
  EXPECT_NEAR(views.back().path_distance_m, path.length_m(), 1e-12);
}

TEST(PathViews, LookAtTheTargetAlongEveryScenePath) {
  const std::vector<GridPath> paths = scenePaths();
  ASSERT_GE(paths.size(), 10u);
  PathViewConfig config;
  config.camera_left_m = 0.022;  // TIAGo++'s lateral offset, to exercise it
  for (const ViewSampling s :
       {ViewSampling::EveryDistance, ViewSampling::EveryKCells, ViewSampling::EveryAzimuthStep}) {
    config.sampling = s;
    for (const GridPath& path : paths) {
      SCOPED_TRACE(static_cast<int>(s));
      expectViewsValid(path, viewsAlongPath(path, kTarget, config), config);
    }
  }
}

TEST(PathViews, SamplingRules) {
  const std::vector<GridPath> paths = scenePaths();
  ASSERT_FALSE(paths.empty());
  PathViewConfig config;
  for (const GridPath& path : paths) {
    const int n = static_cast<int>(path.size());
    config.sampling = ViewSampling::EveryKCells;
    for (const int i : sampleViewPositions(path, kTarget, config))
      EXPECT_TRUE(i % 5 == 0 || i == n - 1) << i;

    // A cell is picked iff it is the first at or past a multiple of every_distance_m.
    config.sampling = ViewSampling::EveryDistance;
    const std::vector<int> idx = sampleViewPositions(path, kTarget, config);
    std::vector<bool> picked(path.size(), false);
    for (const int i : idx) picked[static_cast<std::size_t>(i)] = true;
    const auto bin = [&](int i) {
      return std::floor((path.distance_m[static_cast<std::size_t>(i)] + 1e-12) / 0.4);
    };
    for (int i = 1; i < n - 1; ++i)
      EXPECT_EQ(picked[static_cast<std::size_t>(i)], bin(i) > bin(i - 1)) << i;
    EXPECT_FALSE(picked[0]);
    EXPECT_TRUE(picked[static_cast<std::size_t>(n - 1)]);

    // Views at least azimuth_step_rad apart in azimuth around the target (the goal aside).
    config.sampling = ViewSampling::EveryAzimuthStep;
    const std::vector<int> az = sampleViewPositions(path, kTarget, config);
    const auto azimuth = [&](int i) {
      const Eigen::Vector2d d = path.points_W[static_cast<std::size_t>(i)] - kTarget.head<2>();
      return std::atan2(d.y(), d.x());
    };
    double last = azimuth(0);
    for (std::size_t k = 0; k + 1 < az.size(); ++k) {
      EXPECT_GE(std::abs(wrapAngle(azimuth(az[k]) - last)), config.azimuth_step_rad - 1e-9);
      last = azimuth(az[k]);
    }
  }
}

TEST(PathViews, StartHeightsAndDegeneratePositions) {
  const OccupancyGrid grid(40, 40, kCell, Eigen::Vector2d(0.0, -1.6), CellState::Free);
  std::vector<Eigen::Vector2i> cells;
  for (int i = 0; i < 30; ++i) cells.emplace_back(i, i / 2);  // a mix of diagonal and straight
  const GridPath path = makeGridPath(cells, grid);

  PathViewConfig config;
  config.include_start = true;
  config.camera_heights_m = {1.2};
  const std::vector<PathView> views = viewsAlongPath(path, kTarget, config);
  expectViewsValid(path, views, config);
  EXPECT_EQ(views.front().path_index, 0);
  EXPECT_EQ(views.front().path_distance_m, 0.0);
  EXPECT_EQ(views.front().ig_distance_m, 0.3);  // eq. (2) clamp

  // A path running onto the target's xy: positions with the camera at or past the target get no
  // view, and nothing throws.
  const Eigen::Vector2i tc = grid.worldToCell(kTarget.head<2>());
  const Eigen::Vector3d on_cell(grid.cellCentre_W(tc.x(), tc.y()).x(),
                                grid.cellCentre_W(tc.x(), tc.y()).y(), 0.85);
  std::vector<Eigen::Vector2i> to_target;
  for (int ix = tc.x() - 12; ix <= tc.x(); ++ix) to_target.emplace_back(ix, tc.y());
  const GridPath onto = makeGridPath(to_target, grid);
  const std::vector<PathView> near = viewsAlongPath(onto, on_cell, PathViewConfig{});
  ASSERT_FALSE(near.empty());
  for (const PathView& v : near) {
    const Eigen::Vector3d p_C = v.T_W_C.inverse() * on_cell;
    EXPECT_NEAR(p_C.x(), 0.0, 1e-9);
    EXPECT_GT((on_cell.head<2>() - v.T_W_C.translation().head<2>()).norm(), 0.05 - 1e-12);
    EXPECT_LT(v.path_index, static_cast<int>(onto.size()) - 2);  // last cells too close
  }

  EXPECT_TRUE(viewsAlongPath(GridPath{}, kTarget).empty());
  config.camera_heights_m.clear();
  EXPECT_THROW((void)viewsAlongPath(path, kTarget, config), std::invalid_argument);
}

}  // namespace
}  // namespace apm::core
