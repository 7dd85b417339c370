#pragma once
// A tabletop grasping scene of the internal simulator: floor, table, optional floor obstacles,
// YCB objects resting on the tabletop, the robot's start pose and the grasp target.
// World frame: z up, floor at z = 0. Object geometry comes from an ObjectCatalog by id.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/pose2.hpp"
#include "apm/core/triangle_mesh.hpp"
#include "apm/sim/object_model.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace apm::sim {

// ComplexHard is the paper's "complex, hard grasps": the complex scenes (the same scene for the
// same seed), the hardness is the episode's grasp rule (side grasps only, episode_setup.hpp), as
// the authors' code has no hard scene of its own. ComplexOccluded is our construction: the target
// at the far edge behind a taller object (scene_gen_config.hpp).
enum class SceneKind { Simple, Complex, ComplexHard, ComplexOccluded };

// "simple", "complex", "complex_hard", "complex_occluded".
const char* sceneKindName(SceneKind kind);
// Throws std::invalid_argument for an unknown name.
SceneKind sceneKindFromName(const std::string& name);

// An oriented box in the world (table parts, floor obstacles).
struct OrientedBox {
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();  // box centre and axes
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();        // full extents along the box axes
};

struct Table {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;           // table frame x axis; the generator points it away from the robot
  Eigen::Vector2d top_size_m{0.8, 0.8};
  double height_m = 0.75;         // floor to top surface
  double thickness_m = 0.04;      // of the top slab
  double leg_size_m = 0.05;       // square legs, inset by leg_inset_m from the top's edges
  double leg_inset_m = 0.03;

  // T_W_T: table frame, origin at the centre of the top surface, z up.
  [[nodiscard]] Eigen::Isometry3d T_W_T() const;
  // Top slab first, then the four legs.
  [[nodiscard]] std::vector<OrientedBox> boxes() const;
  bool operator==(const Table&) const = default;
};

// A box standing on the floor.
struct FloorObstacle {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector3d size_m{0.4, 0.4, 0.6};  // z = height

  [[nodiscard]] OrientedBox box() const;
  bool operator==(const FloorObstacle&) const = default;
};

struct ObjectPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // R_W_O, unit

  [[nodiscard]] Eigen::Isometry3d T_W_O() const;
  bool operator==(const ObjectPose& o) const {
    return position_m == o.position_m && orientation.coeffs() == o.orientation.coeffs();
  }
};

struct SceneObject {
  std::string model_id;  // catalogue id, e.g. "025_mug"
  ObjectPose pose;
  bool operator==(const SceneObject&) const = default;
};

struct Scene {
  SceneKind kind = SceneKind::Simple;
  std::uint64_t seed = 0;
  core::Pose2 robot_start;                // base pose at the start; the generator uses the origin
  double floor_size_m = 12.0;             // square floor plane centred on robot_start
  Table table;
  std::vector<FloorObstacle> obstacles;   // complex kinds: one
  std::vector<SceneObject> objects;
  int target_index = 0;                   // into objects
  core::Aabb target_rough_box;            // rough (inflated, shifted) target bounds, world

  bool operator==(const Scene&) const = default;
};

// World bounds of objects[i] / of the target (exact, from the model's parts).
core::Aabb objectWorldAabb(const Scene& scene, std::size_t i,
                           const ObjectCatalog& catalog = ycbCatalog());
core::Aabb targetAabb(const Scene& scene, const ObjectCatalog& catalog = ycbCatalog());

// Tessellated world meshes of every object, in scene.objects order.
std::vector<core::TriangleMesh> objectWorldMeshes(const Scene& scene,
                                                  const ObjectCatalog& catalog = ycbCatalog());
// Everything in one world mesh for the renderer: floor plane (optional), table, obstacles, objects.
core::TriangleMesh sceneWorldMesh(const Scene& scene, const ObjectCatalog& catalog = ycbCatalog(),
                                  bool include_floor = true);
// Boxes the base must avoid: the table's five boxes (optional) followed by the floor obstacles.
std::vector<OrientedBox> obstacleBoxes(const Scene& scene, bool include_table = true);

}  // namespace apm::sim
