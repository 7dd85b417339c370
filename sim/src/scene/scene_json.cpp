#include "apm/sim/scene_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "apm/json/field_reader.hpp"
#include "apm/json/parse.hpp"

namespace apm::sim {
namespace {

using nlohmann::json;

constexpr int kVersion = 1;

json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

using apm::json::ErrorKind;
using apm::json::FieldReader;
using apm::json::Value;

double positive(const Value& v) {
  const double x = v.number();
  if (!(x > 0.0)) v.fail(ErrorKind::OutOfRange, "must be positive");
  return x;
}

template <int N>
Eigen::Matrix<double, N, 1> sizes(const Value& v) {
  const Eigen::Matrix<double, N, 1> x = v.vector<N>();
  if (!(x.array() > 0.0).all()) v.fail(ErrorKind::OutOfRange, "sizes must be positive");
  return x;
}

SceneKind readKind(const Value& v) {
  const std::string& name = v.string();  // outside the try: its error is already named
  try {
    return sceneKindFromName(name);
  } catch (const std::invalid_argument& e) {
    v.fail(ErrorKind::OutOfRange, e.what());
  }
}

core::Pose2 readRobotStart(FieldReader r) {
  r.only({"x_m", "y_m", "yaw_rad"});
  core::Pose2 start;
  start.x_m = r.required("x_m").number();
  start.y_m = r.required("y_m").number();
  start.yaw_rad = r.required("yaw_rad").number();
  return start;
}

Table readTable(FieldReader r) {
  r.only({"center_xy_m", "yaw_rad", "top_size_m", "height_m", "thickness_m", "leg_size_m",
          "leg_inset_m"});
  Table t;
  t.center_xy_m = r.required("center_xy_m").vector<2>();
  t.yaw_rad = r.required("yaw_rad").number();
  t.top_size_m = sizes<2>(r.required("top_size_m"));
  t.height_m = positive(r.required("height_m"));
  t.thickness_m = positive(r.required("thickness_m"));
  if (!(t.thickness_m < t.height_m)) r.fail("thickness_m", "must be below height_m");
  t.leg_size_m = positive(r.required("leg_size_m"));
  t.leg_inset_m = r.required("leg_inset_m").number();
  if (t.leg_inset_m < 0.0) r.fail("leg_inset_m", "must be >= 0");
  if (!(2.0 * (t.leg_inset_m + t.leg_size_m) <= t.top_size_m.minCoeff()))
    r.fail("leg_size_m", "legs do not fit under the top");
  return t;
}

FloorObstacle readObstacle(FieldReader r) {
  r.only({"center_xy_m", "yaw_rad", "size_m"});
  FloorObstacle o;
  o.center_xy_m = r.required("center_xy_m").vector<2>();
  o.yaw_rad = r.required("yaw_rad").number();
  o.size_m = sizes<3>(r.required("size_m"));
  return o;
}

ObjectPose readPose(FieldReader r) {
  r.only({"position_m", "orientation_wxyz"});
  ObjectPose pose;
  pose.position_m = r.required("position_m").vector<3>();
  const Value qv = r.required("orientation_wxyz");
  const Eigen::Vector4d q = qv.vector<4>();
  if (std::abs(q.norm() - 1.0) > 1e-9) qv.fail(ErrorKind::OutOfRange, "expected a unit quaternion");
  pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  return pose;
}

SceneObject readObject(FieldReader r, const ObjectCatalog& catalog) {
  r.only({"id", "pose"});
  SceneObject o;
  const Value id = r.required("id");
  o.model_id = id.string();
  if (catalog.find(o.model_id) == nullptr)
    id.fail(ErrorKind::OutOfRange, "unknown object id '" + o.model_id + "'");
  o.pose = readPose(r.required("pose").object());
  return o;
}

// An index into the objects, of one that may be the target.
int readTargetIndex(const Value& v, const std::vector<SceneObject>& objects,
                    const ObjectCatalog& catalog) {
  const std::int64_t i = v.int64();
  if (i < 0 || i >= static_cast<std::int64_t>(objects.size()))
    v.fail(ErrorKind::OutOfRange, std::to_string(i) + " out of range [0, " +
                                      std::to_string(objects.size()) + ")");
  const std::string& id = objects[static_cast<std::size_t>(i)].model_id;
  if (!catalog.at(id).may_be_target) v.fail(ErrorKind::OutOfRange, "'" + id + "' may not be the target");
  return static_cast<int>(i);
}

core::Aabb readRoughBox(const Value& v) {
  FieldReader r = v.object();
  r.only({"min_m", "max_m"});
  core::Aabb box;
  box.min_m = r.required("min_m").vector<3>();
  box.max_m = r.required("max_m").vector<3>();
  if (!(box.min_m.array() <= box.max_m.array()).all())
    v.fail(ErrorKind::OutOfRange, "min_m must not exceed max_m");
  return box;
}

}  // namespace

nlohmann::json sceneToJson(const Scene& s) {
  json j;
  j["version"] = kVersion;
  j["kind"] = sceneKindName(s.kind);
  j["seed"] = s.seed;
  j["robot_start"] = {{"x_m", s.robot_start.x_m}, {"y_m", s.robot_start.y_m},
                      {"yaw_rad", s.robot_start.yaw_rad}};
  j["floor_size_m"] = s.floor_size_m;
  const Table& t = s.table;
  j["table"] = {{"center_xy_m", vec(t.center_xy_m)}, {"yaw_rad", t.yaw_rad},
                {"top_size_m", vec(t.top_size_m)},   {"height_m", t.height_m},
                {"thickness_m", t.thickness_m},      {"leg_size_m", t.leg_size_m},
                {"leg_inset_m", t.leg_inset_m}};
  j["obstacles"] = json::array();
  for (const auto& o : s.obstacles)
    j["obstacles"].push_back(
        {{"center_xy_m", vec(o.center_xy_m)}, {"yaw_rad", o.yaw_rad}, {"size_m", vec(o.size_m)}});
  j["objects"] = json::array();
  for (const auto& o : s.objects) {
    const auto& q = o.pose.orientation;
    j["objects"].push_back(
        {{"id", o.model_id},
         {"pose", {{"position_m", vec(o.pose.position_m)},
                   {"orientation_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}}}});
  }
  j["target_index"] = s.target_index;
  j["target_rough_box"] = {{"min_m", vec(s.target_rough_box.min_m)},
                           {"max_m", vec(s.target_rough_box.max_m)}};
  return j;
}

std::string sceneToJsonText(const Scene& scene, int indent) { return sceneToJson(scene).dump(indent); }

Scene sceneFromJson(const nlohmann::json& j, const ObjectCatalog& catalog) {
  FieldReader r(j, "scene");
  r.only({"version", "kind", "seed", "robot_start", "floor_size_m", "table", "obstacles",
          "objects", "target_index", "target_rough_box"});
  if (r.required("version").uint64() != kVersion)
    r.fail("version", "unsupported version (expected " + std::to_string(kVersion) + ")");
  Scene s;
  s.kind = readKind(r.required("kind"));
  s.seed = r.required("seed").uint64();
  s.robot_start = readRobotStart(r.required("robot_start").object());
  s.floor_size_m = positive(r.required("floor_size_m"));
  s.table = readTable(r.required("table").object());
  for (const Value& o : r.required("obstacles").elements())
    s.obstacles.push_back(readObstacle(o.object()));
  const Value objects = r.required("objects");
  for (const Value& o : objects.elements()) s.objects.push_back(readObject(o.object(), catalog));
  if (s.objects.empty()) objects.fail(ErrorKind::OutOfRange, "must not be empty");
  s.target_index = readTargetIndex(r.required("target_index"), s.objects, catalog);
  s.target_rough_box = readRoughBox(r.required("target_rough_box"));
  return s;
}

Scene sceneFromJsonText(const std::string& text, const ObjectCatalog& catalog) {
  return sceneFromJson(apm::json::parse(text, "scene"), catalog);
}

void saveSceneJson(const Scene& scene, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << sceneToJsonText(scene) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

Scene loadSceneJson(const std::string& path, const ObjectCatalog& catalog) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return sceneFromJsonText(ss.str(), catalog);
  } catch (const apm::json::JsonError& e) {
    throw e.in(path);
  }
}

}  // namespace apm::sim
