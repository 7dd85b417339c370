#include "apm/sim/scene_collision.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "collision_internal.hpp"

namespace apm::sim {
namespace detail {

std::shared_ptr<fcl::CollisionGeometryd> bvhFromMesh(const core::TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.push_back(v.cast<double>());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                      static_cast<std::size_t>(t[2]));
  if (model->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size())) !=
          fcl::BVH_OK ||
      model->addSubModel(points, tris) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK)
    throw std::runtime_error("FCL: could not build a BVH model");
  model->computeLocalAABB();
  return model;
}

std::shared_ptr<fcl::CollisionGeometryd> makeGeom(const ShapePart& p, bool solid_tubes) {
  switch (p.kind) {
    case PartKind::Box: return std::make_shared<fcl::Boxd>(p.box_size_m);
    case PartKind::Sphere: return std::make_shared<fcl::Sphered>(p.radius_m);
    case PartKind::Cylinder: return std::make_shared<fcl::Cylinderd>(p.radius_m, p.height_m);
    case PartKind::Capsule: return std::make_shared<fcl::Capsuled>(p.radius_m, p.height_m);
    case PartKind::Tube:
      if (solid_tubes) return std::make_shared<fcl::Cylinderd>(p.radius_m, p.height_m);
      return bvhFromMesh(partMesh(p));
    case PartKind::Mesh: return bvhFromMesh(*p.mesh);
  }
  throw std::logic_error("unknown part kind");
}

const std::vector<GeomPart>& CollisionCache::get(const ObjectModel& model) {
  auto it = cache_.find(model.id);
  if (it != cache_.end()) return it->second;
  std::vector<GeomPart> parts;
  for (const auto& p : model.parts) parts.push_back({makeGeom(p, solid_tubes_), &p});
  return cache_.emplace(model.id, std::move(parts)).first->second;
}

Collider makeObjectCollider(CollisionCache& cache, const ObjectModel& model,
                            const Eigen::Isometry3d& T_W_O) {
  Collider c;
  c.aabb = {Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (const auto& gp : cache.get(model)) {
    const Eigen::Isometry3d T = T_W_O * gp.part->T_O_P;
    c.geoms.push_back(gp.geom);
    c.T_W_P.push_back(T);
    const core::Aabb b = partAabb(*gp.part, T);
    c.part_aabbs.push_back(b);
    c.aabb.extend(b.min_m);
    c.aabb.extend(b.max_m);
  }
  return c;
}

Collider makeBoxCollider(const OrientedBox& box) {
  Collider c;
  c.geoms.push_back(std::make_shared<fcl::Boxd>(box.size_m));
  c.T_W_P.push_back(box.T_W_B);
  c.part_aabbs.push_back(partAabb(ShapePart::box(box.size_m, Eigen::Isometry3d::Identity()), box.T_W_B));
  c.aabb = c.part_aabbs.back();
  return c;
}

bool aabbOverlap(const core::Aabb& a, const core::Aabb& b) {
  return (a.min_m.array() <= b.max_m.array()).all() && (b.min_m.array() <= a.max_m.array()).all();
}

bool intersects(const Collider& a, const Collider& b) {
  if (!aabbOverlap(a.aabb, b.aabb)) return false;
  const fcl::CollisionRequestd request;
  for (std::size_t i = 0; i < a.geoms.size(); ++i)
    for (std::size_t j = 0; j < b.geoms.size(); ++j) {
      if (!aabbOverlap(a.part_aabbs[i], b.part_aabbs[j])) continue;
      fcl::CollisionResultd result;
      fcl::collide(a.geoms[i].get(), fcl::Transform3d(a.T_W_P[i].matrix()), b.geoms[j].get(),
                   fcl::Transform3d(b.T_W_P[j].matrix()), request, result);
      if (result.isCollision()) return true;
    }
  return false;
}

}  // namespace detail

std::string describe(const CollisionPair& pair, const Scene& scene) {
  auto name = [&](int i) {
    return (i >= 0 && static_cast<std::size_t>(i) < scene.objects.size())
               ? "objects[" + std::to_string(i) + "] (" + scene.objects[static_cast<std::size_t>(i)].model_id + ")"
               : "objects[" + std::to_string(i) + "]";
  };
  std::ostringstream s;
  s << name(pair.a) << " collides with ";
  switch (pair.kind) {
    case CollisionPair::Kind::ObjectObject: s << name(pair.b); break;
    case CollisionPair::Kind::ObjectTable: s << (pair.b == 0 ? "the table top" : "table leg " + std::to_string(pair.b)); break;
    case CollisionPair::Kind::ObjectObstacle: s << "obstacles[" << pair.b << "]"; break;
  }
  return s.str();
}

std::vector<CollisionPair> findCollisions(const Scene& scene, const ObjectCatalog& catalog) {
  detail::CollisionCache cache(false);
  std::vector<detail::Collider> objs;
  objs.reserve(scene.objects.size());
  for (const auto& o : scene.objects)
    objs.push_back(detail::makeObjectCollider(cache, catalog.at(o.model_id), o.pose.T_W_O()));
  std::vector<detail::Collider> table;
  for (const auto& b : scene.table.boxes()) table.push_back(detail::makeBoxCollider(b));
  std::vector<detail::Collider> obstacles;
  for (const auto& o : scene.obstacles) obstacles.push_back(detail::makeBoxCollider(o.box()));

  std::vector<CollisionPair> out;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const int a = static_cast<int>(i);
    for (std::size_t j = i + 1; j < objs.size(); ++j)
      if (detail::intersects(objs[i], objs[j]))
        out.push_back({CollisionPair::Kind::ObjectObject, a, static_cast<int>(j)});
    for (std::size_t k = 0; k < table.size(); ++k)
      if (detail::intersects(objs[i], table[k]))
        out.push_back({CollisionPair::Kind::ObjectTable, a, static_cast<int>(k)});
    for (std::size_t k = 0; k < obstacles.size(); ++k)
      if (detail::intersects(objs[i], obstacles[k]))
        out.push_back({CollisionPair::Kind::ObjectObstacle, a, static_cast<int>(k)});
  }
  return out;
}

}  // namespace apm::sim
