#include "apm/sim/object_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

// Half extent along world axis i of a segment/disc body: axis a (unit), half length hl, radius r.
Eigen::Vector3d roundHalfExtents(const Eigen::Vector3d& a, double hl, double r, bool disc) {
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) {
    const double ai = std::abs(a[i]);
    // Disc of radius r perpendicular to a: extent r * sqrt(1 - a_i^2); a sphere: r.
    const double radial = disc ? r * std::sqrt(std::max(0.0, 1.0 - ai * ai)) : r;
    e[i] = ai * hl + radial;
  }
  return e;
}

}  // namespace

const char* partKindName(PartKind kind) {
  switch (kind) {
    case PartKind::Box: return "box";
    case PartKind::Sphere: return "sphere";
    case PartKind::Cylinder: return "cylinder";
    case PartKind::Capsule: return "capsule";
    case PartKind::Tube: return "tube";
    case PartKind::Mesh: return "mesh";
  }
  return "unknown";
}

ShapePart ShapePart::box(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Box;
  p.box_size_m = size_m;
  p.T_O_P = T_O_P;
  return p;
}
ShapePart ShapePart::sphere(double radius_m, const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Sphere;
  p.radius_m = radius_m;
  p.T_O_P = T_O_P;
  return p;
}
ShapePart ShapePart::cylinder(double radius_m, double height_m, const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Cylinder;
  p.radius_m = radius_m;
  p.height_m = height_m;
  p.T_O_P = T_O_P;
  return p;
}
ShapePart ShapePart::capsule(double radius_m, double length_m, const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Capsule;
  p.radius_m = radius_m;
  p.height_m = length_m;
  p.T_O_P = T_O_P;
  return p;
}
ShapePart ShapePart::tube(double outer_radius_m, double inner_radius_m, double height_m,
                          double bottom_m, const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Tube;
  p.radius_m = outer_radius_m;
  p.inner_radius_m = inner_radius_m;
  p.height_m = height_m;
  p.bottom_m = bottom_m;
  p.T_O_P = T_O_P;
  return p;
}
ShapePart ShapePart::meshPart(std::shared_ptr<const core::TriangleMesh> mesh,
                              const Eigen::Isometry3d& T_O_P) {
  ShapePart p;
  p.kind = PartKind::Mesh;
  p.mesh = std::move(mesh);
  p.T_O_P = T_O_P;
  return p;
}

std::string ShapePart::validate() const {
  std::ostringstream err;
  if (!T_O_P.matrix().allFinite()) err << "T_O_P must be finite; ";
  switch (kind) {
    case PartKind::Box:
      if (!box_size_m.allFinite() || !(box_size_m.array() > 0.0).all())
        err << "box_size_m must be positive; ";
      break;
    case PartKind::Sphere:
      if (!positiveFinite(radius_m)) err << "radius_m must be positive; ";
      break;
    case PartKind::Cylinder:
      if (!positiveFinite(radius_m)) err << "radius_m must be positive; ";
      if (!positiveFinite(height_m)) err << "height_m must be positive; ";
      break;
    case PartKind::Capsule:
      if (!positiveFinite(radius_m)) err << "radius_m must be positive; ";
      if (!std::isfinite(height_m) || height_m < 0.0) err << "height_m must be >= 0; ";
      break;
    case PartKind::Tube:
      if (!positiveFinite(radius_m)) err << "radius_m must be positive; ";
      if (!positiveFinite(inner_radius_m) || !(inner_radius_m < radius_m))
        err << "inner_radius_m must be in (0, radius_m); ";
      if (!positiveFinite(height_m)) err << "height_m must be positive; ";
      if (!std::isfinite(bottom_m) || bottom_m < 0.0 || !(bottom_m < height_m))
        err << "bottom_m must be in [0, height_m); ";
      break;
    case PartKind::Mesh:
      if (!mesh || mesh->empty()) {
        err << "mesh must have triangles; ";
      } else {
        const int n = static_cast<int>(mesh->vertices.size());
        for (const auto& t : mesh->triangles) {
          if ((t.array() < 0).any() || (t.array() >= n).any()) {
            err << "mesh triangle index out of range; ";
            break;
          }
        }
      }
      break;
  }
  return err.str();
}

std::string ObjectModel::validate() const {
  std::ostringstream err;
  if (id.empty()) err << "id must not be empty; ";
  if (!positiveFinite(mass_kg)) err << "mass_kg must be positive; ";
  if (parts.empty()) err << "parts must not be empty; ";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string e = parts[i].validate();
    if (!e.empty()) err << "parts[" << i << "]: " << e;
  }
  if (resting_orientations.empty()) err << "resting_orientations must not be empty; ";
  for (const auto& q : resting_orientations)
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-9) {
      err << "resting_orientations must be unit quaternions; ";
      break;
    }
  return err.str();
}

core::TriangleMesh partMesh(const ShapePart& part) {
  switch (part.kind) {
    case PartKind::Box: return makeBoxMesh(part.box_size_m);
    case PartKind::Sphere: return makeSphereMesh(part.radius_m);
    case PartKind::Cylinder: return makeCylinderMesh(part.radius_m, part.height_m);
    case PartKind::Capsule: return makeCapsuleMesh(part.radius_m, part.height_m);
    case PartKind::Tube:
      return makeTubeMesh(part.radius_m, part.inner_radius_m, part.height_m, part.bottom_m);
    case PartKind::Mesh: return part.mesh ? *part.mesh : core::TriangleMesh{};
  }
  return {};
}

core::TriangleMesh modelMesh(const ObjectModel& model) {
  core::TriangleMesh out;
  for (const auto& p : model.parts) out.append(partMesh(p).transformed(p.T_O_P));
  return out;
}

core::Aabb partAabb(const ShapePart& part, const Eigen::Isometry3d& T_W_P) {
  const Eigen::Vector3d c = T_W_P.translation();
  const Eigen::Matrix3d R = T_W_P.linear();
  const Eigen::Vector3d axis = R.col(2);
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  switch (part.kind) {
    case PartKind::Box: h = R.cwiseAbs() * (0.5 * part.box_size_m); break;
    case PartKind::Sphere: h.setConstant(part.radius_m); break;
    case PartKind::Cylinder:
    case PartKind::Tube: h = roundHalfExtents(axis, 0.5 * part.height_m, part.radius_m, true); break;
    case PartKind::Capsule:
      h = roundHalfExtents(axis, 0.5 * part.height_m, part.radius_m, false);
      break;
    case PartKind::Mesh: {
      core::Aabb box{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
      if (part.mesh)
        for (const auto& v : part.mesh->vertices) box.extend(T_W_P * v.cast<double>());
      return box;
    }
  }
  return {c - h, c + h};
}

core::Aabb modelAabb(const ObjectModel& model, const Eigen::Isometry3d& T_W_O) {
  core::Aabb box{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (const auto& p : model.parts) {
    const core::Aabb b = partAabb(p, T_W_O * p.T_O_P);
    box.extend(b.min_m);
    box.extend(b.max_m);
  }
  return box;
}

void ObjectCatalog::add(ObjectModel model) {
  const std::string err = model.validate();
  if (!err.empty())
    throw std::invalid_argument("ObjectCatalog::add: model '" + model.id + "': " + err);
  if (find(model.id) != nullptr)
    throw std::invalid_argument("ObjectCatalog::add: duplicate id '" + model.id + "'");
  models_.push_back(std::move(model));
}

const ObjectModel* ObjectCatalog::find(std::string_view id) const {
  for (const auto& m : models_)
    if (m.id == id) return &m;
  return nullptr;
}

const ObjectModel& ObjectCatalog::at(std::string_view id) const {
  const ObjectModel* m = find(id);
  if (m == nullptr) throw std::out_of_range("ObjectCatalog: unknown object id '" + std::string(id) + "'");
  return *m;
}

}  // namespace apm::sim
