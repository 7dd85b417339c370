#pragma once
// FCL side of the scene checks (private to apm_sim; FCL is not part of the public headers).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fcl/geometry/collision_geometry.h>

#include "apm/core/aabb.hpp"
#include "apm/sim/object_model.hpp"
#include "apm/sim/scene.hpp"

namespace apm::sim::detail {

// A BVH over a triangle mesh (vertices in the part frame).
std::shared_ptr<fcl::CollisionGeometryd> bvhFromMesh(const core::TriangleMesh& mesh);
// The FCL shape of a primitive part; with solid_tubes a tube is its full cylinder, otherwise its
// hollow tessellated mesh.
std::shared_ptr<fcl::CollisionGeometryd> makeGeom(const ShapePart& part, bool solid_tubes);

struct GeomPart {
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  const ShapePart* part = nullptr;  // nullptr for plain boxes (table, obstacles)
};

// FCL geometry per model id, built once. With solid_tubes, tubes collide as full cylinders
// (conservative, keeps objects out of a mug's inside); otherwise as their tessellated BVH mesh.
class CollisionCache {
 public:
  explicit CollisionCache(bool solid_tubes) : solid_tubes_(solid_tubes) {}
  const std::vector<GeomPart>& get(const ObjectModel& model);

 private:
  bool solid_tubes_;
  std::map<std::string, std::vector<GeomPart>> cache_;
};

// A posed set of FCL parts with their world bounds.
struct Collider {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geoms;
  std::vector<Eigen::Isometry3d> T_W_P;
  std::vector<core::Aabb> part_aabbs;
  core::Aabb aabb;
};

Collider makeObjectCollider(CollisionCache& cache, const ObjectModel& model,
                            const Eigen::Isometry3d& T_W_O);
Collider makeBoxCollider(const OrientedBox& box);

bool aabbOverlap(const core::Aabb& a, const core::Aabb& b);
bool intersects(const Collider& a, const Collider& b);

}  // namespace apm::sim::detail
