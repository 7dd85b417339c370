#include "apm/sim/scene.hpp"

#include <stdexcept>

#include "apm/sim/mesh_primitives.hpp"

namespace apm::sim {
namespace {

Eigen::Isometry3d planar(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

const SceneObject& objectAt(const Scene& scene, std::size_t i) {
  if (i >= scene.objects.size())
    throw std::out_of_range("scene object index " + std::to_string(i) + " out of range");
  return scene.objects[i];
}

}  // namespace

const char* sceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::Simple: return "simple";
    case SceneKind::Complex: return "complex";
    case SceneKind::ComplexHard: return "complex_hard";
    case SceneKind::ComplexOccluded: return "complex_occluded";
  }
  return "unknown";
}

SceneKind sceneKindFromName(const std::string& name) {
  if (name == "simple") return SceneKind::Simple;
  if (name == "complex") return SceneKind::Complex;
  if (name == "complex_hard") return SceneKind::ComplexHard;
  if (name == "complex_occluded") return SceneKind::ComplexOccluded;
  throw std::invalid_argument("unknown scene kind '" + name +
                              "' (expected simple, complex, complex_hard or complex_occluded)");
}

Eigen::Isometry3d Table::T_W_T() const {
  return planar(center_xy_m.x(), center_xy_m.y(), height_m, yaw_rad);
}

std::vector<OrientedBox> Table::boxes() const {
  const Eigen::Isometry3d T = T_W_T();
  std::vector<OrientedBox> out;
  OrientedBox top;
  top.T_W_B = T * Eigen::Translation3d(0, 0, -0.5 * thickness_m);
  top.size_m = Eigen::Vector3d(top_size_m.x(), top_size_m.y(), thickness_m);
  out.push_back(top);
  const double leg_h = height_m - thickness_m;
  const double lx = 0.5 * top_size_m.x() - leg_inset_m - 0.5 * leg_size_m;
  const double ly = 0.5 * top_size_m.y() - leg_inset_m - 0.5 * leg_size_m;
  for (const double sx : {1.0, -1.0})
    for (const double sy : {1.0, -1.0}) {
      OrientedBox leg;
      leg.T_W_B = T * Eigen::Translation3d(sx * lx, sy * ly, -height_m + 0.5 * leg_h);
      leg.size_m = Eigen::Vector3d(leg_size_m, leg_size_m, leg_h);
      out.push_back(leg);
    }
  return out;
}

OrientedBox FloorObstacle::box() const {
  return {planar(center_xy_m.x(), center_xy_m.y(), 0.5 * size_m.z(), yaw_rad), size_m};
}

Eigen::Isometry3d ObjectPose::T_W_O() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = orientation.toRotationMatrix();
  T.translation() = position_m;
  return T;
}

core::Aabb objectWorldAabb(const Scene& scene, std::size_t i, const ObjectCatalog& catalog) {
  const SceneObject& o = objectAt(scene, i);
  return modelAabb(catalog.at(o.model_id), o.pose.T_W_O());
}

core::Aabb targetAabb(const Scene& scene, const ObjectCatalog& catalog) {
  if (scene.target_index < 0) throw std::out_of_range("scene target_index is negative");
  return objectWorldAabb(scene, static_cast<std::size_t>(scene.target_index), catalog);
}

std::vector<core::TriangleMesh> objectWorldMeshes(const Scene& scene, const ObjectCatalog& catalog) {
  std::vector<core::TriangleMesh> out;
  out.reserve(scene.objects.size());
  for (const auto& o : scene.objects)
    out.push_back(modelMesh(catalog.at(o.model_id)).transformed(o.pose.T_W_O()));
  return out;
}

core::TriangleMesh sceneWorldMesh(const Scene& scene, const ObjectCatalog& catalog,
                                  bool include_floor) {
  core::TriangleMesh out;
  if (include_floor)
    out.append(makePlaneMesh(scene.floor_size_m)
                   .transformed(planar(scene.robot_start.x_m, scene.robot_start.y_m, 0.0, 0.0)));
  for (const auto& b : obstacleBoxes(scene, true)) out.append(makeBoxMesh(b.size_m).transformed(b.T_W_B));
  for (const auto& m : objectWorldMeshes(scene, catalog)) out.append(m);
  return out;
}

std::vector<OrientedBox> obstacleBoxes(const Scene& scene, bool include_table) {
  std::vector<OrientedBox> out;
  if (include_table) out = scene.table.boxes();
  for (const auto& o : scene.obstacles) out.push_back(o.box());
  return out;
}

}  // namespace apm::sim
