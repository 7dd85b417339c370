#include "approach_check.hpp"

#include <array>
#include <memory>
#include <stdexcept>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "bullet_scene.hpp"
#include "../scene/collision_internal.hpp"

namespace apm::sim::physics {
namespace {

using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;

// Tubes stay hollow: fingers may go inside a mug.
GeomPtr partGeom(const ShapePart& p) { return detail::makeGeom(p, /*solid_tubes=*/false); }

core::Aabb boxAabb(const Eigen::Isometry3d& T_W_B, const Eigen::Vector3d& half) {
  const Eigen::Vector3d h = T_W_B.linear().cwiseAbs() * half;
  return {T_W_B.translation() - h, T_W_B.translation() + h};
}

bool overlap(const core::Aabb& a, const core::Aabb& b) {
  return (a.min_m.array() <= b.max_m.array()).all() && (b.min_m.array() <= a.max_m.array()).all();
}

bool collide(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& T_a,
             const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& T_b) {
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, fcl::Transform3d(T_a.matrix()), &b, fcl::Transform3d(T_b.matrix()), request,
               result);
  return result.isCollision();
}

}  // namespace

std::vector<std::string> approachCollisions(const Scene& scene, const Eigen::Isometry3d& T_W_G,
                                            const core::GripperModel& gripper,
                                            double pre_grasp_offset_m,
                                            const ObjectCatalog& catalog) {
  static const std::array<const char*, 3> kGripperNames{"finger -y", "finger +y", "palm"};
  struct Swept {
    fcl::Boxd shape;
    Eigen::Isometry3d T_W_B;
    core::Aabb aabb;
  };
  std::vector<Swept> swept;
  for (const auto& b : core::gripperBoxes(T_W_G, gripper)) {
    // Stretched back along its z axis by the approach distance.
    const Eigen::Vector3d half = b.half_extents_m + Eigen::Vector3d(0, 0, 0.5 * pre_grasp_offset_m);
    const Eigen::Isometry3d T = b.T_W_B * Eigen::Translation3d(0, 0, -0.5 * pre_grasp_offset_m);
    swept.push_back({fcl::Boxd(2.0 * half), T, boxAabb(T, half)});
  }

  std::vector<std::string> hits;
  const auto report = [&](std::size_t g, const std::string& what) {
    hits.push_back(std::string(kGripperNames[g]) + " vs " + what);
  };

  // Floor: the half-space z <= 0.
  const fcl::Halfspaced floor(fcl::Vector3d(0, 0, 1), 0.0);
  for (std::size_t g = 0; g < swept.size(); ++g)
    if (swept[g].aabb.min_m.z() <= 0.0 &&
        collide(swept[g].shape, swept[g].T_W_B, floor, Eigen::Isometry3d::Identity()))
      report(g, "floor");

  const auto checkBox = [&](const OrientedBox& box, const std::string& name) {
    const fcl::Boxd shape(box.size_m);
    const core::Aabb aabb = boxAabb(box.T_W_B, 0.5 * box.size_m);
    for (std::size_t g = 0; g < swept.size(); ++g)
      if (overlap(swept[g].aabb, aabb) && collide(swept[g].shape, swept[g].T_W_B, shape, box.T_W_B))
        report(g, name);
  };
  const std::vector<OrientedBox> table = scene.table.boxes();
  for (std::size_t i = 0; i < table.size(); ++i) checkBox(table[i], tableBoxName(i));
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    checkBox(scene.obstacles[i].box(), "obstacle " + std::to_string(i));

  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectModel& model = catalog.at(scene.objects[i].model_id);
    const Eigen::Isometry3d T_W_O = scene.objects[i].pose.T_W_O();
    const core::Aabb object_box = modelAabb(model, T_W_O);
    for (std::size_t g = 0; g < swept.size(); ++g) {
      if (!overlap(swept[g].aabb, object_box)) continue;
      for (const auto& part : model.parts) {
        const Eigen::Isometry3d T_W_P = T_W_O * part.T_O_P;
        if (!overlap(swept[g].aabb, partAabb(part, T_W_P))) continue;
        if (collide(swept[g].shape, swept[g].T_W_B, *partGeom(part), T_W_P)) {
          report(g, objectName(scene, i));
          break;  // one report per gripper box and object
        }
      }
    }
  }
  return hits;
}

}  // namespace apm::sim::physics
