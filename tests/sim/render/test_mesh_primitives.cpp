#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

using core::TriangleMesh;
constexpr double kPi = std::numbers::pi;

// Every directed edge appears exactly once and its reverse exactly once: the surface is closed
// (each edge shared by exactly two triangles) and consistently oriented.
void expectClosedAndOriented(const TriangleMesh& mesh) {
  ASSERT_FALSE(mesh.empty());
  std::map<std::pair<int, int>, int> directed;
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], n);
      ++directed[{t[k], t[(k + 1) % 3]}];
    }
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    EXPECT_GT((b - a).cross(c - a).norm(), 1e-12) << "degenerate triangle";
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto it = directed.find({edge.second, edge.first});
    if (count != 1 || it == directed.end() || it->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << "edges not shared by exactly two consistently oriented triangles";
  // Every vertex is used.
  std::vector<int> used(static_cast<std::size_t>(n), 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = 1;
  for (int i = 0; i < n; ++i) EXPECT_TRUE(used[static_cast<std::size_t>(i)]) << "vertex " << i;
}

double signedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// For shapes convex about the origin: each face normal points away from the origin.
void expectNormalsOutward(const TriangleMesh& mesh) {
  int inward = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    if ((b - a).cross(c - a).dot(centroid) <= 0.0) ++inward;
  }
  EXPECT_EQ(inward, 0);
}

// Area of the regular N-gon inscribed in a circle of radius r.
double polygonArea(double r, int n) {
  return 0.5 * n * r * r * std::sin(2.0 * kPi / n);
}

TEST(MeshPrimitives, BoxIsClosedOutwardWithExactVolume) {
  const Eigen::Vector3d size(0.4, 0.3, 0.7);
  const TriangleMesh box = makeBoxMesh(size);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  expectClosedAndOriented(box);
  expectNormalsOutward(box);
  EXPECT_NEAR(signedVolume(box), size.prod(), 1e-7);
  for (const auto& v : box.vertices) {
    EXPECT_NEAR(std::abs(v.x()), 0.2, 1e-7);
    EXPECT_NEAR(std::abs(v.y()), 0.15, 1e-7);
    EXPECT_NEAR(std::abs(v.z()), 0.35, 1e-7);
  }
}

TEST(MeshPrimitives, SphereIsClosedOutwardWithExactRadius) {
  for (const int segments : {4, 5, 12, 48, 256}) {
    SCOPED_TRACE(segments);
    const double r = 0.3;
    const TriangleMesh sphere = makeSphereMesh(r, segments);
    expectClosedAndOriented(sphere);
    expectNormalsOutward(sphere);
    for (const auto& v : sphere.vertices) EXPECT_NEAR(v.cast<double>().norm(), r, 1e-7);
    const double exact = 4.0 / 3.0 * kPi * r * r * r;
    const double vol = signedVolume(sphere);
    EXPECT_GT(vol, 0.0);
    EXPECT_LT(vol, exact);  // inscribed
    if (segments >= 48) {
      EXPECT_NEAR(vol / exact, 1.0, segments >= 256 ? 4e-4 : 1e-2);
    }
  }
  EXPECT_EQ(makeSphereMesh(1.0, 48).vertices.size(), 2u + 23u * 48u);
}

TEST(MeshPrimitives, CylinderIsClosedOutwardWithExactVolume) {
  const double r = 0.04;
  const double h = 0.12;
  for (const int segments : {3, 48}) {
    SCOPED_TRACE(segments);
    const TriangleMesh cyl = makeCylinderMesh(r, h, segments);
    expectClosedAndOriented(cyl);
    expectNormalsOutward(cyl);
    EXPECT_NEAR(signedVolume(cyl), polygonArea(r, segments) * h, 1e-9);
    for (const auto& v : cyl.vertices) {
      const double rho = std::hypot(double{v.x()}, double{v.y()});
      EXPECT_TRUE(std::abs(rho - r) < 1e-7 || rho < 1e-9);
      EXPECT_NEAR(std::abs(v.z()), h / 2, 1e-7);
    }
  }
}

TEST(MeshPrimitives, CapsuleIsClosedOutwardWithExactRadius) {
  const double r = 0.05;
  for (const double length : {0.0, 0.2}) {
    SCOPED_TRACE(length);
    const TriangleMesh cap = makeCapsuleMesh(r, length, 32);
    expectClosedAndOriented(cap);
    expectNormalsOutward(cap);
    for (const auto& v : cap.vertices) {
      // Distance to the segment between the sphere centres is the radius.
      const double z = std::clamp(double{v.z()}, -length / 2, length / 2);
      const double d = (v.cast<double>() - Eigen::Vector3d(0, 0, z)).norm();
      EXPECT_NEAR(d, r, 1e-7);
    }
    const double exact = kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r;
    const double vol = signedVolume(cap);
    EXPECT_LT(vol, exact);
    EXPECT_NEAR(vol / exact, 1.0, 0.02);
  }
}

TEST(MeshPrimitives, TubeIsClosedOutwardWithExactVolume) {
  const double ro = 0.045;
  const double ri = 0.04;
  const double h = 0.1;
  const double b = 0.008;
  const int n = 48;
  const TriangleMesh tube = makeTubeMesh(ro, ri, h, b, n);
  expectClosedAndOriented(tube);
  const double expected = polygonArea(ro, n) * h - polygonArea(ri, n) * (h - b);
  EXPECT_NEAR(signedVolume(tube), expected, 1e-9);
  for (const auto& v : tube.vertices) {
    const double rho = std::hypot(double{v.x()}, double{v.y()});
    EXPECT_TRUE(rho < 1e-9 || std::abs(rho - ro) < 1e-7 || std::abs(rho - ri) < 1e-7) << rho;
  }
  // The inner floor faces up (into the cavity), the underside down.
  int up = 0;
  int down = 0;
  for (const auto& t : tube.triangles) {
    const Eigen::Vector3d a = tube.vertices[t[0]].cast<double>();
    const Eigen::Vector3d nrm = (tube.vertices[t[1]].cast<double>() - a)
                                    .cross(tube.vertices[t[2]].cast<double>() - a);
    const bool flat = std::abs(tube.vertices[t[0]].z() - tube.vertices[t[1]].z()) < 1e-7 &&
                      std::abs(tube.vertices[t[0]].z() - tube.vertices[t[2]].z()) < 1e-7;
    if (!flat) continue;
    if (std::abs(a.z() - (-h / 2 + b)) < 1e-7) {
      EXPECT_GT(nrm.z(), 0.0);
      ++up;
    }
    if (std::abs(a.z() + h / 2) < 1e-7) {
      EXPECT_LT(nrm.z(), 0.0);
      ++down;
    }
  }
  EXPECT_EQ(up, n);
  EXPECT_EQ(down, n);
}

TEST(MeshPrimitives, PlaneFacesUp) {
  const TriangleMesh plane = makePlaneMesh(4.0);
  ASSERT_EQ(plane.triangles.size(), 2u);
  double area = 0.0;
  for (const auto& t : plane.triangles) {
    const Eigen::Vector3d a = plane.vertices[t[0]].cast<double>();
    const Eigen::Vector3d nrm =
        (plane.vertices[t[1]].cast<double>() - a).cross(plane.vertices[t[2]].cast<double>() - a);
    EXPECT_GT(nrm.z(), 0.0);
    area += 0.5 * nrm.norm();
  }
  EXPECT_NEAR(area, 16.0, 1e-9);
  for (const auto& v : plane.vertices) {
    EXPECT_EQ(v.z(), 0.0f);
    EXPECT_NEAR(std::abs(v.x()), 2.0, 1e-7);
    EXPECT_NEAR(std::abs(v.y()), 2.0, 1e-7);
  }
}

TEST(MeshPrimitives, BadArgumentsThrow) {
  EXPECT_THROW(makeBoxMesh(Eigen::Vector3d(0.1, 0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(makeSphereMesh(-1.0), std::invalid_argument);
  EXPECT_THROW(makeSphereMesh(1.0, 3), std::invalid_argument);
  EXPECT_THROW(makeCylinderMesh(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(makeCapsuleMesh(0.1, -0.1), std::invalid_argument);
  EXPECT_THROW(makeTubeMesh(0.04, 0.05, 0.1, 0.01), std::invalid_argument);
  EXPECT_THROW(makeTubeMesh(0.05, 0.04, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(makePlaneMesh(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace apm::sim
