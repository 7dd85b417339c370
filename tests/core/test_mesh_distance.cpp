#include <gtest/gtest.h>

#include "apm/core/mesh_distance.hpp"

namespace apm::core {
namespace {

TriangleMesh unitSquareZ0() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(ClosestPointOnTriangle, FaceEdgeAndVertexRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointOnTriangle({0.2, 0.2, 0.5}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_TRUE(closestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(closestPointOnTriangle({2, -0.5, 0}, a, b, c).isApprox(b));
  EXPECT_TRUE(closestPointOnTriangle({0.5, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(closestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

TEST(MeshDistance, MatchesBruteForceAndClampsAtMax) {
  const TriangleMesh m = unitSquareZ0();
  const MeshDistance dist(m, Aabb{{0, 0, -0.1}, {1, 1, 0.1}}, 0.05, 0.01);
  EXPECT_NEAR(dist.distance({0.5, 0.5, 0.02}), 0.02, 1e-12);
  EXPECT_NEAR(dist.distance({0.3, 0.7, -0.031}), 0.031, 1e-12);
  EXPECT_NEAR(dist.distance({1.03, 0.5, 0.0}), 0.03, 1e-12);  // beside an edge
  EXPECT_DOUBLE_EQ(dist.distance({0.5, 0.5, 0.2}), 0.05);     // beyond max
}

}  // namespace
}  // namespace apm::core
