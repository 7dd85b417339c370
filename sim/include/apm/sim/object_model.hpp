#pragma once
// Rigid objects built from primitive parts, and a catalogue of them by id.
//
// An object's own frame O: z up in its upright resting pose, origin on its bottom (z = 0 at its
// lowest point) below the centre of its main body (the box's centre, the mug's axis).
// Every part has a local pose T_O_P (part frame P -> object frame O); primitive conventions follow
// mesh_primitives.hpp: parts are centred at their frame's origin, cylinders/capsules/tubes along z.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/core/aabb.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::sim {

enum class PartKind { Box, Sphere, Cylinder, Capsule, Tube, Mesh };

// "box", "sphere", "cylinder", "capsule", "tube", "mesh".
const char* partKindName(PartKind kind);

struct ShapePart {
  PartKind kind = PartKind::Box;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // Box: full extents along x, y, z
  double radius_m = 0.0;        // Sphere, Cylinder, Capsule; Tube: outer radius
  double inner_radius_m = 0.0;  // Tube only
  double height_m = 0.0;        // Cylinder, Tube: full height; Capsule: length between sphere centres
  double bottom_m = 0.0;        // Tube only: thickness of the closed bottom (at z = -height_m / 2)
  std::shared_ptr<const core::TriangleMesh> mesh;  // Mesh only: vertices in the part frame
  Eigen::Isometry3d T_O_P = Eigen::Isometry3d::Identity();

  static ShapePart box(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& T_O_P);
  static ShapePart sphere(double radius_m, const Eigen::Isometry3d& T_O_P);
  static ShapePart cylinder(double radius_m, double height_m, const Eigen::Isometry3d& T_O_P);
  static ShapePart capsule(double radius_m, double length_m, const Eigen::Isometry3d& T_O_P);
  static ShapePart tube(double outer_radius_m, double inner_radius_m, double height_m,
                        double bottom_m, const Eigen::Isometry3d& T_O_P);
  static ShapePart meshPart(std::shared_ptr<const core::TriangleMesh> mesh,
                            const Eigen::Isometry3d& T_O_P);

  // Empty string when usable, otherwise what is wrong.
  [[nodiscard]] std::string validate() const;
};

struct ObjectModel {
  std::string id;                 // e.g. "025_mug"
  std::string name;               // e.g. "mug"
  double mass_kg = 0.0;
  Eigen::Vector3d nominal_size_m = Eigen::Vector3d::Zero();  // outer bounds of the upright pose
  std::vector<ShapePart> parts;
  bool may_be_target = true;      // false for the large cracker box and bleach cleanser
  // Stable resting orientations q_rest (object frame -> a frame whose z is world up); the first is
  // upright (identity). A placed object has R_W_O = Rz(yaw) * q_rest.
  std::vector<Eigen::Quaterniond> resting_orientations{Eigen::Quaterniond::Identity()};

  [[nodiscard]] std::string validate() const;
};

// Tessellated part in its own frame P / whole model in the object frame O.
core::TriangleMesh partMesh(const ShapePart& part);
core::TriangleMesh modelMesh(const ObjectModel& model);

// Exact axis-aligned bounds in frame W of a part posed by T_W_P (curved parts analytically,
// mesh parts from their vertices) and of a whole model posed by T_W_O.
core::Aabb partAabb(const ShapePart& part, const Eigen::Isometry3d& T_W_P);
core::Aabb modelAabb(const ObjectModel& model, const Eigen::Isometry3d& T_W_O);

// Object models by id. Not thread-safe for add(); const use is.
class ObjectCatalog {
 public:
  // Throws std::invalid_argument on a duplicate id or an invalid model.
  void add(ObjectModel model);
  [[nodiscard]] const ObjectModel* find(std::string_view id) const;  // nullptr if unknown
  // Throws std::out_of_range naming the id if unknown.
  [[nodiscard]] const ObjectModel& at(std::string_view id) const;
  [[nodiscard]] const std::vector<ObjectModel>& models() const { return models_; }

 private:
  std::vector<ObjectModel> models_;
};

}  // namespace apm::sim
