#pragma once
// A robot description read from a URDF file: links, joints, limits and simple collision shapes.
// Only the subset the project needs is read (no inertia, visuals, meshes, mimic or transmission).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apm::robot {

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

struct UrdfJoint {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent_link;
  std::string child_link;
  Eigen::Isometry3d T_parent_joint = Eigen::Isometry3d::Identity();  // <origin>
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();                    // unit, joint frame
  double lower = 0.0;  // rad or m; continuous joints get -inf / +inf
  double upper = 0.0;
  double velocity_limit = 0.0;  // rad/s or m/s
};

enum class ShapeType { Box, Cylinder, Sphere };

// A collision shape in its link frame. Cylinders are along the shape frame's z (URDF).
struct UrdfShape {
  ShapeType type = ShapeType::Box;
  Eigen::Isometry3d T_link_shape = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double length_m = 0.0;
};

struct UrdfLink {
  std::string name;
  std::vector<UrdfShape> collisions;
};

struct UrdfModel {
  std::string name;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;

  // nullptr when absent.
  [[nodiscard]] const UrdfLink* findLink(const std::string& link_name) const;
  [[nodiscard]] const UrdfJoint* findJoint(const std::string& joint_name) const;
  // The joint whose child is link_name, nullptr for the root.
  [[nodiscard]] const UrdfJoint* parentJoint(const std::string& link_name) const;
};

struct UrdfParseResult {
  UrdfModel model;
  std::string error;  // empty on success; otherwise what is wrong and where
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// Parses URDF text; checks that every joint names existing links, that each link has at most
// one parent, and that the tree has exactly one root.
UrdfParseResult parseUrdf(const std::string& xml_text);
UrdfParseResult loadUrdfFile(const std::string& path);

// URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad);

}  // namespace apm::robot
