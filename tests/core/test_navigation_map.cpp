#include <gtest/gtest.h>

#include "analytic_depth.hpp"
#include "apm/core/navigation_map.hpp"

namespace apm::core {
namespace {

using test::AnalyticScene;
using test::lookAt;

TEST(OccupancyGrid, WorldCellHelpersAndInflation) {
  OccupancyGrid g(100, 100, 0.08, {-4.0, -4.0}, CellState::Free);
  EXPECT_EQ(g.worldToCell({0.0, 0.0}), Eigen::Vector2i(50, 50));
  EXPECT_EQ(g.worldToCell({-4.0, -3.93}), Eigen::Vector2i(0, 0));
  EXPECT_TRUE(g.cellCentre_W(50, 50).isApprox(Eigen::Vector2d(0.04, 0.04)));
  EXPECT_EQ(g.at(-1, 0), CellState::Unknown);
  g.set(50, 50, CellState::Occupied);
  const OccupancyGrid inf = g.inflated(0.32);  // 4 cells
  EXPECT_EQ(inf.at(54, 50), CellState::Occupied);
  EXPECT_EQ(inf.at(55, 50), CellState::Free);
  EXPECT_EQ(inf.at(53, 53), CellState::Free);  // sqrt(18) > 4
  EXPECT_EQ(inf.at(52, 53), CellState::Occupied);
  EXPECT_EQ(g.count(CellState::Occupied), 1u);
  EXPECT_THROW(OccupancyGrid(0, 1, 0.1, {0, 0}), std::invalid_argument);
}

TEST(NavigationMap, ConfigDefaults) {
  const NavigationMap::Config c;
  EXPECT_EQ(c.cellsXY(), 100);
  EXPECT_EQ(c.cellsZ(), 25);
  EXPECT_TRUE(c.validate().empty());
  NavigationMap::Config bad;
  bad.pixel_stride = 0;
  EXPECT_NE(bad.validate().find("pixel_stride"), std::string::npos);
  EXPECT_THROW(NavigationMap{bad}, std::invalid_argument);
  const NavigationMap map;
  const OccupancyGrid g = map.grid();
  EXPECT_EQ(g.width(), 100);
  EXPECT_EQ(g.count(CellState::Unknown), 10000u);
}

TEST(NavigationMap, FloorAndBoxGiveOccupiedFreeAndUnknownShadow) {
  AnalyticScene scene;
  scene.floor = true;
  const Aabb box{{0.02, -0.29, 0.0}, {0.38, 0.29, 0.6}};  // edges off the cell boundaries
  scene.boxes.push_back(box);
  const auto in = test::intrinsics320();
  const auto T = lookAt({-1.5, 0.0, 1.1}, {0.5, 0.0, 0.0});
  NavigationMap map;
  map.integrate(scene.render(in, T), in, T);
  const OccupancyGrid g = map.grid();
  // The whole footprint of the box (its top is seen from above).
  for (double x = 0.04; x < 0.4; x += 0.08)
    for (double y = -0.26; y < 0.3; y += 0.08)
      EXPECT_EQ(g.atWorld({x, y}), CellState::Occupied) << x << "," << y;
  // Seen floor in front of the box.
  for (double x = -0.6; x < -0.1; x += 0.08)
    for (double y = -0.2; y < 0.2; y += 0.08) EXPECT_EQ(g.atWorld({x, y}), CellState::Free) << x << "," << y;
  // The shadow behind the box (rays over its top edge meet the floor only at x ~ 2.7).
  for (double x = 0.55; x < 1.8; x += 0.08)
    for (double y = -0.15; y < 0.15; y += 0.08)
      EXPECT_EQ(g.atWorld({x, y}), CellState::Unknown) << x << "," << y;
  // Floor beyond the shadow, in range.
  EXPECT_EQ(g.atWorld({2.8, 0.0}), CellState::Free);
  // Behind the camera: never seen.
  EXPECT_EQ(g.atWorld({-3.0, 0.0}), CellState::Unknown);
  EXPECT_EQ(g.count(CellState::Occupied), 5u * 8u);  // 0.4 x 0.6 m -> 5 x 7.5 cells, no spill
}

TEST(NavigationMap, RaysUnderATableDoNotClearIt) {
  AnalyticScene scene;
  scene.floor = true;
  const Aabb top{{0.5, -0.4, 0.70}, {1.3, 0.4, 0.74}};  // a table top without legs
  scene.boxes.push_back(top);
  const auto in = test::intrinsics320();
  NavigationMap map;
  // Views from two sides at 1.1 m, and a low view that sees the floor under the table.
  for (const auto& T : {lookAt({-1.0, 0.0, 1.1}, {0.9, 0.0, 0.4}), lookAt({0.9, -2.0, 1.1}, {0.9, 0.0, 0.4}),
                        lookAt({-1.2, 0.1, 0.3}, {0.9, 0.0, 0.1})})
    map.integrate(scene.render(in, T), in, T);
  const OccupancyGrid g = map.grid();
  int occupied = 0, cells = 0;
  for (double x = 0.54; x < 1.3; x += 0.08)
    for (double y = -0.36; y < 0.4; y += 0.08) {
      ++cells;
      if (g.atWorld({x, y}) == CellState::Occupied) ++occupied;
      else ADD_FAILURE() << "not occupied: " << x << "," << y << " state " << int(g.atWorld({x, y}));
    }
  EXPECT_EQ(occupied, cells);
  // The floor under the table was seen (the low view), yet the cells stay Occupied.
  const Eigen::Vector2i c = g.worldToCell({0.8, 0.0});
  EXPECT_TRUE(map.floorSeen(c.x(), c.y()));
}

TEST(NavigationMap, MarkFreeAndFarReadings) {
  NavigationMap map;
  map.markFree({1.0, 1.0}, 0.3);
  const OccupancyGrid g = map.grid();
  EXPECT_EQ(g.atWorld({1.0, 1.0}), CellState::Free);
  EXPECT_EQ(g.atWorld({1.25, 1.0}), CellState::Free);
  EXPECT_EQ(g.atWorld({1.45, 1.0}), CellState::Unknown);
  // A wall beyond max range: only cleared space, never a hit; zero readings clear nothing.
  AnalyticScene scene;
  scene.boxes.push_back({{5.5, -3.0, 0.0}, {5.6, 3.0, 2.0}});
  const auto in = test::intrinsics320();
  const auto T = lookAt({0.0, 0.0, 1.0}, {5.0, 0.0, 1.0});
  NavigationMap far_map;
  far_map.integrate(scene.render(in, T), in, T);
  EXPECT_EQ(far_map.grid().count(CellState::Occupied), 0u);
  NavigationMap::Config cfg;
  NavigationMap zero_map(cfg);
  zero_map.integrate(DepthImage(in.width_px, in.height_px), in, T);
  EXPECT_EQ(zero_map.grid().count(CellState::Unknown), 10000u);
}

}  // namespace
}  // namespace apm::core
