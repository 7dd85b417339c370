#include "apm/robot/urdf.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <tinyxml2.h>

namespace apm::robot {
namespace {

// Reads "a b c" into v; false when the attribute is malformed.
bool parseVector3(const char* text, Eigen::Vector3d& v) {
  if (text == nullptr) return false;
  std::istringstream in(text);
  in >> v.x() >> v.y() >> v.z();
  if (in.fail()) return false;
  std::string rest;
  in >> rest;
  return rest.empty() && v.allFinite();
}

// <origin xyz rpy> with both attributes optional (URDF default: identity).
std::string parseOrigin(const tinyxml2::XMLElement* parent, Eigen::Isometry3d& T) {
  T = Eigen::Isometry3d::Identity();
  const tinyxml2::XMLElement* origin = parent->FirstChildElement("origin");
  if (origin == nullptr) return {};
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (const char* s = origin->Attribute("xyz"); s != nullptr && !parseVector3(s, xyz))
    return std::string("bad origin xyz \"") + s + "\"";
  if (const char* s = origin->Attribute("rpy"); s != nullptr && !parseVector3(s, rpy))
    return std::string("bad origin rpy \"") + s + "\"";
  T.linear() = rotationFromRpy(rpy.x(), rpy.y(), rpy.z());
  T.translation() = xyz;
  return {};
}

std::string parseShape(const tinyxml2::XMLElement* collision, UrdfShape& shape) {
  if (std::string err = parseOrigin(collision, shape.T_link_shape); !err.empty()) return err;
  const tinyxml2::XMLElement* geometry = collision->FirstChildElement("geometry");
  if (geometry == nullptr) return "collision without <geometry>";
  if (const auto* box = geometry->FirstChildElement("box")) {
    shape.type = ShapeType::Box;
    if (!parseVector3(box->Attribute("size"), shape.box_size_m) ||
        (shape.box_size_m.array() <= 0.0).any())
      return "box needs a positive size=\"x y z\"";
    return {};
  }
  if (const auto* cyl = geometry->FirstChildElement("cylinder")) {
    shape.type = ShapeType::Cylinder;
    if (cyl->QueryDoubleAttribute("radius", &shape.radius_m) != tinyxml2::XML_SUCCESS ||
        cyl->QueryDoubleAttribute("length", &shape.length_m) != tinyxml2::XML_SUCCESS ||
        !(shape.radius_m > 0.0) || !(shape.length_m > 0.0))
      return "cylinder needs positive radius and length";
    return {};
  }
  if (const auto* sphere = geometry->FirstChildElement("sphere")) {
    shape.type = ShapeType::Sphere;
    if (sphere->QueryDoubleAttribute("radius", &shape.radius_m) != tinyxml2::XML_SUCCESS ||
        !(shape.radius_m > 0.0))
      return "sphere needs a positive radius";
    return {};
  }
  return "unsupported collision geometry (box, cylinder or sphere expected)";
}

std::string parseJoint(const tinyxml2::XMLElement* el, UrdfJoint& joint) {
  const char* name = el->Attribute("name");
  const char* type = el->Attribute("type");
  if (name == nullptr) return "joint without name";
  joint.name = name;
  const std::string where = "joint \"" + joint.name + "\": ";
  if (type == nullptr) return where + "missing type";
  const std::string t = type;
  if (t == "fixed") joint.type = JointType::Fixed;
  else if (t == "revolute") joint.type = JointType::Revolute;
  else if (t == "continuous") joint.type = JointType::Continuous;
  else if (t == "prismatic") joint.type = JointType::Prismatic;
  else return where + "unsupported type \"" + t + "\"";
  const auto* parent = el->FirstChildElement("parent");
  const auto* child = el->FirstChildElement("child");
  if (parent == nullptr || parent->Attribute("link") == nullptr) return where + "missing <parent link>";
  if (child == nullptr || child->Attribute("link") == nullptr) return where + "missing <child link>";
  joint.parent_link = parent->Attribute("link");
  joint.child_link = child->Attribute("link");
  if (std::string err = parseOrigin(el, joint.T_parent_joint); !err.empty()) return where + err;
  if (const auto* axis = el->FirstChildElement("axis")) {
    if (!parseVector3(axis->Attribute("xyz"), joint.axis) || joint.axis.norm() < 1e-9)
      return where + "bad <axis xyz>";
    joint.axis.normalize();
  }
  if (joint.type == JointType::Continuous) {
    joint.lower = -std::numeric_limits<double>::infinity();
    joint.upper = std::numeric_limits<double>::infinity();
  }
  if (joint.type == JointType::Revolute || joint.type == JointType::Prismatic) {
    const auto* limit = el->FirstChildElement("limit");
    if (limit == nullptr) return where + "revolute/prismatic joint needs <limit>";
    if (limit->QueryDoubleAttribute("lower", &joint.lower) != tinyxml2::XML_SUCCESS ||
        limit->QueryDoubleAttribute("upper", &joint.upper) != tinyxml2::XML_SUCCESS)
      return where + "<limit> needs lower and upper";
    if (!(joint.lower <= joint.upper)) return where + "limit lower > upper";
  }
  if (const auto* limit = el->FirstChildElement("limit"))
    limit->QueryDoubleAttribute("velocity", &joint.velocity_limit);
  return {};
}

}  // namespace

Eigen::Matrix3d rotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

const UrdfLink* UrdfModel::findLink(const std::string& link_name) const {
  for (const auto& l : links)
    if (l.name == link_name) return &l;
  return nullptr;
}
const UrdfJoint* UrdfModel::findJoint(const std::string& joint_name) const {
  for (const auto& j : joints)
    if (j.name == joint_name) return &j;
  return nullptr;
}
const UrdfJoint* UrdfModel::parentJoint(const std::string& link_name) const {
  for (const auto& j : joints)
    if (j.child_link == link_name) return &j;
  return nullptr;
}

namespace {

// A link whose parent joints do not lead to the root (they go round a cycle), or nullptr.
const std::string* linkCutOffFromRoot(const UrdfModel& model) {
  for (const auto& link : model.links) {
    const std::string* at = &link.name;
    std::size_t steps = 0;
    while (const UrdfJoint* joint = model.parentJoint(*at)) {
      if (++steps > model.links.size()) return &link.name;
      at = &joint->parent_link;
    }
  }
  return nullptr;
}

}  // namespace

UrdfParseResult parseUrdf(const std::string& xml_text) {
  UrdfParseResult result;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml_text.c_str(), xml_text.size()) != tinyxml2::XML_SUCCESS) {
    result.error = std::string("URDF is not valid XML: ") + doc.ErrorStr();
    return result;
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    result.error = "URDF has no <robot> element";
    return result;
  }
  UrdfModel& model = result.model;
  if (const char* name = robot->Attribute("name")) model.name = name;
  for (const auto* el = robot->FirstChildElement("link"); el; el = el->NextSiblingElement("link")) {
    UrdfLink link;
    if (el->Attribute("name") == nullptr) {
      result.error = "link without name";
      return result;
    }
    link.name = el->Attribute("name");
    if (model.findLink(link.name) != nullptr) {
      result.error = "duplicate link \"" + link.name + "\"";
      return result;
    }
    for (const auto* c = el->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      UrdfShape shape;
      if (std::string err = parseShape(c, shape); !err.empty()) {
        result.error = "link \"" + link.name + "\": " + err;
        return result;
      }
      link.collisions.push_back(shape);
    }
    model.links.push_back(std::move(link));
  }
  std::map<std::string, int> parents;
  for (const auto* el = robot->FirstChildElement("joint"); el; el = el->NextSiblingElement("joint")) {
    UrdfJoint joint;
    if (std::string err = parseJoint(el, joint); !err.empty()) {
      result.error = err;
      return result;
    }
    if (model.findJoint(joint.name) != nullptr) {
      result.error = "duplicate joint \"" + joint.name + "\"";
      return result;
    }
    if (model.findLink(joint.parent_link) == nullptr || model.findLink(joint.child_link) == nullptr) {
      result.error = "joint \"" + joint.name + "\" names an unknown link";
      return result;
    }
    if (++parents[joint.child_link] > 1) {
      result.error = "link \"" + joint.child_link + "\" has more than one parent joint";
      return result;
    }
    model.joints.push_back(std::move(joint));
  }
  int roots = 0;
  for (const auto& l : model.links) roots += parents.count(l.name) == 0 ? 1 : 0;
  if (roots != 1) {
    result.error = "URDF must form one tree (found " + std::to_string(roots) + " root links)";
    return result;
  }
  // One root and one parent each still allows a cycle beside the root: a link on it never
  // leads to the root, and a walk up from it would never end.
  if (const std::string* cut_off = linkCutOffFromRoot(model)) {
    result.error = "URDF must form one tree (link \"" + *cut_off + "\" is on a cycle of joints)";
    return result;
  }
  return result;
}

UrdfParseResult loadUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    UrdfParseResult result;
    result.error = "cannot open URDF file \"" + path + "\"";
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  UrdfParseResult result = parseUrdf(text.str());
  if (!result.ok()) result.error = path + ": " + result.error;
  return result;
}

}  // namespace apm::robot
