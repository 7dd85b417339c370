#include "apm/sim/mesh_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace apm::sim {
namespace {

void requirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(name) + " must be positive and finite");
  }
}

// One point of a surface-of-revolution profile in the (rho, z) half-plane; rho == 0 is a pole.
struct ProfilePoint {
  double rho_m;
  double z_m;
};

// Revolves a profile polyline about the z axis. The profile must start and end on the axis
// (poles) and run so that the solid's outward normal is the profile tangent rotated by +90 deg in
// the (rho, z) plane (e.g. north pole -> south pole down the outside of a sphere). Interior
// points must have rho > 0. Adjacent rings share vertices, so the result is closed.
core::TriangleMesh revolveProfile(const std::vector<ProfilePoint>& profile, int segments) {
  core::TriangleMesh mesh;
  const auto n = static_cast<std::size_t>(segments);
  // First vertex index of each profile point (poles have one vertex, rings `segments`).
  std::vector<int> first(profile.size());
  for (std::size_t k = 0; k < profile.size(); ++k) {
    first[k] = static_cast<int>(mesh.vertices.size());
    const ProfilePoint& p = profile[k];
    const bool pole = (k == 0 || k + 1 == profile.size());
    if (pole) {
      mesh.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(p.z_m));
      continue;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double phi = 2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(n);
      mesh.vertices.emplace_back(static_cast<float>(p.rho_m * std::cos(phi)),
                                 static_cast<float>(p.rho_m * std::sin(phi)),
                                 static_cast<float>(p.z_m));
    }
  }
  const int seg = segments;
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    const bool a_pole = (k == 0);
    const bool b_pole = (k + 2 == profile.size());
    const int a = first[k];
    const int b = first[k + 1];
    for (int j = 0; j < seg; ++j) {
      const int jn = (j + 1) % seg;
      if (a_pole) {
        mesh.triangles.emplace_back(a, b + j, b + jn);
      } else if (b_pole) {
        mesh.triangles.emplace_back(a + j, b, a + jn);
      } else {
        mesh.triangles.emplace_back(a + j, b + j, b + jn);
        mesh.triangles.emplace_back(a + j, b + jn, a + jn);
      }
    }
  }
  return mesh;
}

// Profile of a hemisphere of radius r centred at z = centre_m: from the pole (top or bottom) to
// the equator, quarter_steps steps; the equator itself is included.
void appendHemisphere(std::vector<ProfilePoint>& profile, double r, double centre_m,
                      int quarter_steps, bool top) {
  for (int k = 0; k <= quarter_steps; ++k) {
    const int step = top ? k : quarter_steps - k;
    const double theta = 0.5 * std::numbers::pi * static_cast<double>(step) /
                         static_cast<double>(quarter_steps);
    const double rho = (step == 0) ? 0.0 : r * std::sin(theta);
    const double z = top ? centre_m + r * std::cos(theta) : centre_m - r * std::cos(theta);
    profile.push_back({rho, step == quarter_steps ? centre_m : z});
  }
}

}  // namespace

core::TriangleMesh makeBoxMesh(const Eigen::Vector3d& size_m) {
  for (int i = 0; i < 3; ++i) requirePositive(size_m[i], "box size");
  const Eigen::Vector3d h = 0.5 * size_m;
  core::TriangleMesh mesh;
  // Vertex i has x = +h.x if bit 0 is set, y = +h.y for bit 1, z = +h.z for bit 2.
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(static_cast<float>((i & 1) ? h.x() : -h.x()),
                               static_cast<float>((i & 2) ? h.y() : -h.y()),
                               static_cast<float>((i & 4) ? h.z() : -h.z()));
  }
  auto quad = [&mesh](int a, int b, int c, int d) {  // CCW seen from outside
    mesh.triangles.emplace_back(a, b, c);
    mesh.triangles.emplace_back(a, c, d);
  };
  quad(1, 3, 7, 5);  // +x
  quad(0, 4, 6, 2);  // -x
  quad(2, 6, 7, 3);  // +y
  quad(0, 1, 5, 4);  // -y
  quad(4, 5, 7, 6);  // +z
  quad(0, 2, 3, 1);  // -z
  return mesh;
}

core::TriangleMesh makeSphereMesh(double radius_m, int segments) {
  requirePositive(radius_m, "sphere radius_m");
  if (segments < 4) throw std::invalid_argument("sphere segments must be >= 4");
  const int rings = segments / 2;
  std::vector<ProfilePoint> profile;
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * static_cast<double>(i) / static_cast<double>(rings);
    const double rho = (i == 0 || i == rings) ? 0.0 : radius_m * std::sin(theta);
    const double z = (i == 0) ? radius_m : (i == rings ? -radius_m : radius_m * std::cos(theta));
    profile.push_back({rho, z});
  }
  return revolveProfile(profile, segments);
}

core::TriangleMesh makeCylinderMesh(double radius_m, double height_m, int segments) {
  requirePositive(radius_m, "cylinder radius_m");
  requirePositive(height_m, "cylinder height_m");
  if (segments < 3) throw std::invalid_argument("cylinder segments must be >= 3");
  const double hz = 0.5 * height_m;
  return revolveProfile({{0.0, hz}, {radius_m, hz}, {radius_m, -hz}, {0.0, -hz}}, segments);
}

core::TriangleMesh makeCapsuleMesh(double radius_m, double length_m, int segments) {
  requirePositive(radius_m, "capsule radius_m");
  if (!(length_m >= 0.0) || !std::isfinite(length_m)) {
    throw std::invalid_argument("capsule length_m must be >= 0 and finite");
  }
  if (segments < 4) throw std::invalid_argument("capsule segments must be >= 4");
  const int quarter = std::max(1, segments / 4);
  const double hz = 0.5 * length_m;
  std::vector<ProfilePoint> profile;
  appendHemisphere(profile, radius_m, hz, quarter, /*top=*/true);
  std::vector<ProfilePoint> bottom;
  appendHemisphere(bottom, radius_m, -hz, quarter, /*top=*/false);
  // With zero length both equators coincide: keep one.
  const std::size_t skip = (length_m == 0.0) ? 1 : 0;
  profile.insert(profile.end(), bottom.begin() + static_cast<std::ptrdiff_t>(skip), bottom.end());
  return revolveProfile(profile, segments);
}

core::TriangleMesh makeTubeMesh(double outer_radius_m, double inner_radius_m, double height_m,
                                double bottom_m, int segments) {
  requirePositive(outer_radius_m, "tube outer_radius_m");
  requirePositive(inner_radius_m, "tube inner_radius_m");
  requirePositive(height_m, "tube height_m");
  requirePositive(bottom_m, "tube bottom_m");
  if (!(inner_radius_m < outer_radius_m)) {
    throw std::invalid_argument("tube inner_radius_m must be below outer_radius_m");
  }
  if (!(bottom_m < height_m)) throw std::invalid_argument("tube bottom_m must be below height_m");
  if (segments < 3) throw std::invalid_argument("tube segments must be >= 3");
  const double hz = 0.5 * height_m;
  const double floor_z = -hz + bottom_m;
  // From the centre of the inner floor, up the inner wall, over the rim, down the outside and
  // in along the underside.
  return revolveProfile({{0.0, floor_z},
                         {inner_radius_m, floor_z},
                         {inner_radius_m, hz},
                         {outer_radius_m, hz},
                         {outer_radius_m, -hz},
                         {0.0, -hz}},
                        segments);
}

core::TriangleMesh makePlaneMesh(double side_m) {
  requirePositive(side_m, "plane side_m");
  const auto h = static_cast<float>(0.5 * side_m);
  core::TriangleMesh mesh;
  mesh.vertices = {{-h, -h, 0.0f}, {h, -h, 0.0f}, {h, h, 0.0f}, {-h, h, 0.0f}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

}  // namespace apm::sim
