#include "object_shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace apm::sim::physics {
namespace {

constexpr double kPi = std::numbers::pi;

struct Piece {
  btCollisionShape* shape = nullptr;
  Eigen::Isometry3d T_O_S = Eigen::Isometry3d::Identity();
  double volume_m3 = 0.0;
};

double safeMargin(double margin_m, double smallest_half_extent_m) {
  return std::min(margin_m, 0.1 * smallest_half_extent_m);
}

btCylinderShapeZ* makeCylinder(BulletWorld& world, double radius_m, double height_m,
                               double margin_m) {
  auto* s = world.own(
      std::make_unique<btCylinderShapeZ>(btVector3(radius_m, radius_m, 0.5 * height_m)));
  s->setMargin(safeMargin(margin_m, std::min(radius_m, 0.5 * height_m)));  // keeps the outer size
  return s;
}

// Volume and centroid of a closed mesh (divergence theorem over tetrahedra from the origin);
// counter-clockwise outside gives a positive volume.
struct MeshMass {
  double volume_m3 = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
MeshMass meshMass(const core::TriangleMesh& mesh) {
  MeshMass m;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    const double v = a.dot(b.cross(c)) / 6.0;
    m.volume_m3 += v;
    moment += v * (a + b + c) / 4.0;
  }
  if (std::abs(m.volume_m3) > 1e-12) m.centroid = moment / m.volume_m3;
  m.volume_m3 = std::abs(m.volume_m3);
  return m;
}

void addTube(BulletWorld& world, const ShapePart& p, const ShapeSettings& s,
             std::vector<Piece>& out) {
  const int n = s.tube_wall_segments;
  const double wall = p.radius_m - p.inner_radius_m;
  const double ring_h = p.height_m - p.bottom_m;
  // Faces tangent to the outer circle: adjacent boxes share their outer corners, so the ring has
  // no gaps (the inner side overlaps a little instead).
  const double side = 2.0 * p.radius_m * std::tan(kPi / n);
  const double r_mid = 0.5 * (p.radius_m + p.inner_radius_m);
  const Eigen::Vector3d half(0.5 * wall, 0.5 * side, 0.5 * ring_h);
  btBoxShape* box = makeBox(world, half, s.collision_margin_m);  // shared by all segments
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * kPi * k / n;
    Eigen::Isometry3d T_P_S = Eigen::Isometry3d::Identity();
    T_P_S.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_P_S.translation() = Eigen::Vector3d(r_mid * std::cos(a), r_mid * std::sin(a), 0.5 * p.bottom_m);
    out.push_back({box, p.T_O_P * T_P_S, wall * side * ring_h});
  }
  if (p.bottom_m > 0.0) {
    Eigen::Isometry3d T_P_S = Eigen::Isometry3d::Identity();
    T_P_S.translation().z() = -0.5 * p.height_m + 0.5 * p.bottom_m;
    out.push_back({makeCylinder(world, p.radius_m, p.bottom_m, s.collision_margin_m),
                   p.T_O_P * T_P_S, kPi * p.radius_m * p.radius_m * p.bottom_m});
  }
}

void addPart(BulletWorld& world, const ShapePart& p, const ShapeSettings& s,
             std::vector<Piece>& out) {
  const double r = p.radius_m;
  switch (p.kind) {
    case PartKind::Box: {
      const Eigen::Vector3d half = 0.5 * p.box_size_m;
      out.push_back({makeBox(world, half, s.collision_margin_m), p.T_O_P, p.box_size_m.prod()});
      return;
    }
    case PartKind::Sphere:  // margin = radius: exact
      out.push_back({world.own(std::make_unique<btSphereShape>(r)), p.T_O_P, 4.0 / 3.0 * kPi * r * r * r});
      return;
    case PartKind::Cylinder:
      out.push_back({makeCylinder(world, r, p.height_m, s.collision_margin_m), p.T_O_P,
                     kPi * r * r * p.height_m});
      return;
    case PartKind::Capsule:  // height = distance between the sphere centres, as ShapePart's
      out.push_back({world.own(std::make_unique<btCapsuleShapeZ>(r, p.height_m)), p.T_O_P,
                     kPi * r * r * p.height_m + 4.0 / 3.0 * kPi * r * r * r});
      return;
    case PartKind::Tube: addTube(world, p, s, out); return;
    case PartKind::Mesh: {
      // The compound takes each child's origin as its centre of mass, so the hull is centred on
      // the mesh's centroid; an open or inconsistently wound mesh has no usable volume and is
      // weighed and centred by its bounds instead.
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
      Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
      for (const auto& v : p.mesh->vertices) {
        lo = lo.cwiseMin(v.cast<double>());
        hi = hi.cwiseMax(v.cast<double>());
      }
      MeshMass mm = meshMass(*p.mesh);
      if (!(mm.volume_m3 > 1e-12)) mm = {(hi - lo).prod(), 0.5 * (lo + hi)};
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : p.mesh->vertices) hull->addPoint(toBt(v.cast<double>() - mm.centroid), false);
      hull->recalcLocalAabb();
      hull->setMargin(s.collision_margin_m);  // grows the hull by the margin (Bullet's convention)
      out.push_back({world.own(std::move(hull)), p.T_O_P * Eigen::Translation3d(mm.centroid),
                     mm.volume_m3});
      return;
    }
  }
  throw std::logic_error("unknown part kind");
}

}  // namespace

btBoxShape* makeBox(BulletWorld& world, const Eigen::Vector3d& half_extents_m, double margin_m) {
  auto* box = world.own(std::make_unique<btBoxShape>(toBt(half_extents_m)));
  box->setMargin(safeMargin(margin_m, half_extents_m.minCoeff()));  // keeps the outer size
  return box;
}

ObjectShape buildObjectShape(BulletWorld& world, const ObjectModel& model,
                             const ShapeSettings& settings) {
  std::vector<Piece> pieces;
  for (const auto& part : model.parts) addPart(world, part, settings, pieces);
  double total_volume = 0.0;
  for (const auto& p : pieces) total_volume += p.volume_m3;
  if (pieces.empty() || !(total_volume > 0.0))
    throw std::invalid_argument("model '" + model.id + "' has no volume for the physics");

  auto* compound = world.own(std::make_unique<btCompoundShape>(false, static_cast<int>(pieces.size())));
  std::vector<btScalar> masses;
  masses.reserve(pieces.size());
  for (const auto& p : pieces) {
    compound->addChildShape(toBt(p.T_O_S), p.shape);
    masses.push_back(model.mass_kg * p.volume_m3 / total_volume);
  }
  ObjectShape out;
  btTransform principal;
  compound->calculatePrincipalAxisTransform(masses.data(), principal, out.inertia);
  // Children into the principal frame C, so the body's origin is the centre of mass and its
  // inertia tensor is diagonal.
  const btTransform C_from_O = principal.inverse();
  for (int i = 0; i < compound->getNumChildShapes(); ++i)
    compound->updateChildTransform(i, C_from_O * compound->getChildTransform(i), false);
  compound->recalculateLocalAabb();
  out.shape = compound;
  out.T_O_C = toEigen(principal);
  return out;
}

}  // namespace apm::sim::physics
