#include "apm/sim/scene_json.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

namespace apm::sim {
namespace {

using nlohmann::json;

constexpr int kVersion = 1;

json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

std::string typeName(const json& j) { return j.type_name(); }

const json& field(const json& obj, const char* key, const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(path + "." + key, "missing field");
  return *it;
}

void expectObject(const json& j, const std::string& path, std::initializer_list<const char*> keys) {
  if (!j.is_object()) bad(path, "expected an object, got " + typeName(j));
  for (const auto& [k, v] : j.items()) {
    bool known = false;
    for (const char* key : keys) known = known || k == key;
    if (!known) bad(path + "." + k, "unknown field");
  }
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) bad(path, "expected a number, got " + typeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) bad(path, "must be finite");
  return v;
}

double positive(const json& j, const std::string& path) {
  const double v = number(j, path);
  if (!(v > 0.0)) bad(path, "must be positive");
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> numbers(const json& j, const std::string& path, bool must_be_positive) {
  const std::string what = "expected " + std::to_string(N) + " numbers";
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) bad(path, what);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    const json& e = j[static_cast<std::size_t>(i)];
    if (!e.is_number()) bad(path, what);
    v[i] = e.get<double>();
    if (!std::isfinite(v[i])) bad(path, what + " (all finite)");
    if (must_be_positive && !(v[i] > 0.0)) bad(path, "sizes must be positive");
  }
  return v;
}

std::uint64_t unsignedInt(const json& j, const std::string& path) {
  // A parsed "2" is number_unsigned; a json built in code from an int is number_integer.
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(j.get<std::int64_t>());
  bad(path, "expected a non-negative integer, got " + j.dump());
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
  const std::string P = "scene";
  expectObject(j, P, {"version", "kind", "seed", "robot_start", "floor_size_m", "table", "obstacles",
                      "objects", "target_index", "target_rough_box"});
  Scene s;
  if (unsignedInt(field(j, "version", P), P + ".version") != kVersion)
    bad(P + ".version", "unsupported version (expected " + std::to_string(kVersion) + ")");
  {
    const json& k = field(j, "kind", P);
    if (!k.is_string()) bad(P + ".kind", "expected a string, got " + typeName(k));
    try {
      s.kind = sceneKindFromName(k.get<std::string>());
    } catch (const std::invalid_argument& e) {
      bad(P + ".kind", e.what());
    }
  }
  s.seed = unsignedInt(field(j, "seed", P), P + ".seed");
  {
    const std::string p = P + ".robot_start";
    const json& r = field(j, "robot_start", P);
    expectObject(r, p, {"x_m", "y_m", "yaw_rad"});
    s.robot_start.x_m = number(field(r, "x_m", p), p + ".x_m");
    s.robot_start.y_m = number(field(r, "y_m", p), p + ".y_m");
    s.robot_start.yaw_rad = number(field(r, "yaw_rad", p), p + ".yaw_rad");
  }
  s.floor_size_m = positive(field(j, "floor_size_m", P), P + ".floor_size_m");
  {
    const std::string p = P + ".table";
    const json& t = field(j, "table", P);
    expectObject(t, p, {"center_xy_m", "yaw_rad", "top_size_m", "height_m", "thickness_m",
                        "leg_size_m", "leg_inset_m"});
    Table& tb = s.table;
    tb.center_xy_m = numbers<2>(field(t, "center_xy_m", p), p + ".center_xy_m", false);
    tb.yaw_rad = number(field(t, "yaw_rad", p), p + ".yaw_rad");
    tb.top_size_m = numbers<2>(field(t, "top_size_m", p), p + ".top_size_m", true);
    tb.height_m = positive(field(t, "height_m", p), p + ".height_m");
    tb.thickness_m = positive(field(t, "thickness_m", p), p + ".thickness_m");
    if (!(tb.thickness_m < tb.height_m)) bad(p + ".thickness_m", "must be below height_m");
    tb.leg_size_m = positive(field(t, "leg_size_m", p), p + ".leg_size_m");
    tb.leg_inset_m = number(field(t, "leg_inset_m", p), p + ".leg_inset_m");
    if (tb.leg_inset_m < 0.0) bad(p + ".leg_inset_m", "must be >= 0");
    if (!(2.0 * (tb.leg_inset_m + tb.leg_size_m) <= tb.top_size_m.minCoeff()))
      bad(p + ".leg_size_m", "legs do not fit under the top");
  }
  {
    const json& obs = field(j, "obstacles", P);
    if (!obs.is_array()) bad(P + ".obstacles", "expected an array, got " + typeName(obs));
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string p = P + ".obstacles[" + std::to_string(i) + "]";
      expectObject(obs[i], p, {"center_xy_m", "yaw_rad", "size_m"});
      FloorObstacle o;
      o.center_xy_m = numbers<2>(field(obs[i], "center_xy_m", p), p + ".center_xy_m", false);
      o.yaw_rad = number(field(obs[i], "yaw_rad", p), p + ".yaw_rad");
      o.size_m = numbers<3>(field(obs[i], "size_m", p), p + ".size_m", true);
      s.obstacles.push_back(o);
    }
  }
  {
    const json& objs = field(j, "objects", P);
    if (!objs.is_array()) bad(P + ".objects", "expected an array, got " + typeName(objs));
    if (objs.empty()) bad(P + ".objects", "must not be empty");
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string p = P + ".objects[" + std::to_string(i) + "]";
      expectObject(objs[i], p, {"id", "pose"});
      SceneObject o;
      const json& id = field(objs[i], "id", p);
      if (!id.is_string()) bad(p + ".id", "expected a string, got " + typeName(id));
      o.model_id = id.get<std::string>();
      if (catalog.find(o.model_id) == nullptr) bad(p + ".id", "unknown object id '" + o.model_id + "'");
      const std::string pp = p + ".pose";
      const json& pose = field(objs[i], "pose", p);
      expectObject(pose, pp, {"position_m", "orientation_wxyz"});
      o.pose.position_m = numbers<3>(field(pose, "position_m", pp), pp + ".position_m", false);
      const Eigen::Vector4d q =
          numbers<4>(field(pose, "orientation_wxyz", pp), pp + ".orientation_wxyz", false);
      if (std::abs(q.norm() - 1.0) > 1e-9) bad(pp + ".orientation_wxyz", "expected a unit quaternion");
      o.pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
      s.objects.push_back(o);
    }
  }
  {
    const json& ti = field(j, "target_index", P);
    if (!ti.is_number_integer()) bad(P + ".target_index", "expected an integer, got " + ti.dump());
    const auto v = ti.get<std::int64_t>();
    if (v < 0 || v >= static_cast<std::int64_t>(s.objects.size()))
      bad(P + ".target_index", std::to_string(v) + " out of range [0, " +
                                   std::to_string(s.objects.size()) + ")");
    s.target_index = static_cast<int>(v);
    const std::string& tid = s.objects[static_cast<std::size_t>(v)].model_id;
    if (!catalog.at(tid).may_be_target) bad(P + ".target_index", "'" + tid + "' may not be the target");
  }
  {
    const std::string p = P + ".target_rough_box";
    const json& b = field(j, "target_rough_box", P);
    expectObject(b, p, {"min_m", "max_m"});
    s.target_rough_box.min_m = numbers<3>(field(b, "min_m", p), p + ".min_m", false);
    s.target_rough_box.max_m = numbers<3>(field(b, "max_m", p), p + ".max_m", false);
    if (!(s.target_rough_box.min_m.array() <= s.target_rough_box.max_m.array()).all())
      bad(p, "min_m must not exceed max_m");
  }
  return s;
}

Scene sceneFromJsonText(const std::string& text, const ObjectCatalog& catalog) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("scene: ") + e.what());
  }
  return sceneFromJson(j, catalog);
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
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace apm::sim
