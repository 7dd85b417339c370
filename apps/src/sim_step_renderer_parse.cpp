// An episode and its steps read back from the JSON the server keeps: the request (scene file
// format, rough target), the record's config (camera, TSDF) and attempts, and the snapshots.
#include <atomic>
#include <cmath>
#include <exception>
#include <string>

#include <Eigen/Geometry>

#include "apm/io/config_json.hpp"
#include "apm/json/parse.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/mesh_primitives.hpp"
#include "apm/sim/scene_json.hpp"
#include "sim_step_renderer_views.hpp"
#include "user_target.hpp"

namespace apm::app::render {
namespace {

[[noreturn]] void unreadable(const std::string& field, const std::string& what) {
  throw server::ApiError(422, "out_of_range", std::string("cannot draw: ").append(field).append(": ").append(what),
                         field);
}

Eigen::Vector3d vec3(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3) throw std::invalid_argument("expected 3 numbers");
  const Eigen::Vector3d v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw std::invalid_argument("expected finite numbers");
  return v;
}

Eigen::Isometry3d pose(const nlohmann::json& j) {
  const nlohmann::json& q = j.at("orientation_wxyz");
  if (!q.is_array() || q.size() != 4) throw std::invalid_argument("orientation_wxyz: expected 4 numbers");
  Eigen::Quaterniond r(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  if (!(r.norm() > 0.5)) throw std::invalid_argument("orientation_wxyz: not a unit quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = r.normalized().toRotationMatrix();
  T.translation() = vec3(j.at("position_m"));
  return T;
}

// Object colours (never the target's red).
const std::vector<Eigen::Vector3f>& objectPalette() {
  static const std::vector<Eigen::Vector3f> palette{
      {0.20f, 0.45f, 0.85f}, {0.25f, 0.70f, 0.35f}, {0.95f, 0.75f, 0.15f}, {0.60f, 0.35f, 0.75f},
      {0.15f, 0.70f, 0.75f}, {0.85f, 0.50f, 0.20f}, {0.55f, 0.55f, 0.30f}};
  return palette;
}

void shadeScene(EpisodeModel& e) {
  auto world = std::make_shared<sim::ShadedTriangles>();
  auto table = std::make_shared<sim::ShadedTriangles>();
  const sim::Scene& s = e.scene;
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(s.robot_start.x_m, s.robot_start.y_m, 0.0);
  sim::shadeMesh(sim::makePlaneMesh(s.floor_size_m).transformed(floor), {0.86f, 0.86f, 0.83f}, *world);
  for (const sim::OrientedBox& b : s.table.boxes()) {
    const core::TriangleMesh m = sim::makeBoxMesh(b.size_m).transformed(b.T_W_B);
    sim::shadeMesh(m, {0.62f, 0.46f, 0.30f}, *world);
    sim::shadeMesh(m, {0.62f, 0.46f, 0.30f}, *table);
  }
  for (const sim::FloorObstacle& o : s.obstacles) {
    const sim::OrientedBox b = o.box();
    sim::shadeMesh(sim::makeBoxMesh(b.size_m).transformed(b.T_W_B), {0.35f, 0.38f, 0.43f}, *world);
  }
  const std::vector<core::TriangleMesh> objects = sim::objectWorldMeshes(s);
  const auto& palette = objectPalette();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const bool target = static_cast<int>(i) == s.target_index;
    sim::shadeMesh(objects[i], target ? kTargetColor : palette[i % palette.size()], *world);
  }
  e.world = std::move(world);
  e.table_only = std::move(table);
}

}  // namespace

EpisodeModel parseEpisode(const server::StepInput& input) {
  EpisodeModel e;
  const nlohmann::json& request = input.request;
  try {
    e.scene = sim::sceneFromJson(request.at("scene"));
  } catch (const std::exception& ex) {
    unreadable("scene", ex.what());
  }
  e.rough_W = e.scene.target_rough_box;
  if (const auto t = request.find("target"); t != request.end() && !t->is_null()) {
    // The backend's rule and margins (the server's runner uses the default generator config).
    PickedTarget picked;
    try {
      picked = pickTarget(e.scene, *t, sim::SceneGenConfig{});
    } catch (const std::exception& ex) {
      unreadable("target", ex.what());
    }
    if (picked.object >= 0) e.scene.target_index = picked.object;
    e.rough_W = picked.rough_box_W;
  }
  std::string config_text;
  try {
    config_text = input.result.at("config_json").get<std::string>();
    const nlohmann::json config = apm::json::parse(config_text, "config_json");
    io::fromJson(config.at("camera"), e.camera);
    io::fromJson(config.at("policy").at("perception").at("tsdf"), e.tsdf);
    e.tsdf.num_threads = 1;  // the render thread integrates alone (the grid does not depend on it)
  } catch (const std::exception& ex) {
    unreadable("result", ex.what());
  }
  static std::atomic<std::uint64_t> next_serial{1};
  e.serial = next_serial++;
  e.key = episodeKey(input);
  e.tsdf_cleared_after = tsdfClearedAfter(input);
  shadeScene(e);
  e.depth_mesh = sim::sceneWorldMesh(e.scene);
  return e;
}

std::vector<std::size_t> tsdfClearedAfter(const server::StepInput& input) {
  std::vector<std::size_t> out;
  try {
    const std::string criterion = input.request.value("criterion", "reference");
    const auto it = input.result.find("attempts");
    if (it == input.result.end()) return out;
    for (const nlohmann::json& a : *it) {
      const std::string outcome = a.at(criterion).get<std::string>();
      if (outcome != "success" && outcome != "no_ik") out.push_back(a.at("step").get<std::size_t>());
    }
  } catch (const std::exception& ex) {
    unreadable("result", ex.what());
  }
  return out;
}

std::string episodeKey(const server::StepInput& input) {
  std::string key = input.request.dump();
  if (const auto it = input.result.find("config_json"); it != input.result.end() && it->is_string())
    key.append(it->get_ref<const std::string&>());
  return key;
}

Step parseStep(const std::string& snapshot_text) {
  Step s;
  try {
    const nlohmann::json j = apm::json::parse(snapshot_text, "snapshot");
    const nlohmann::json& base = j.at("base");
    s.base_W = {base.at("x_m").get<double>(), base.at("y_m").get<double>(), base.at("yaw_rad").get<double>()};
    s.T_W_C = pose(j.at("T_W_C"));
    for (const nlohmann::json& p : j.at("paths")) {
      StepPath path;
      for (const nlohmann::json& q : p.at("points_m")) path.points_W.emplace_back(q.at(0).get<double>(), q.at(1).get<double>());
      for (const nlohmann::json& v : p.at("views")) {
        path.view_poses_W.push_back(pose(v.at("T_W_C")));
        path.view_ig.push_back(v.at("ig").get<double>());
      }
      path.utility = p.at("utility").get<double>();
      s.paths.push_back(std::move(path));
    }
    s.chosen_path = j.at("chosen_path").get<int>();
    for (const nlohmann::json& g : j.at("grasps")) s.grasps.push_back({pose(g.at("T_W_G")), g.at("stable").get<bool>()});
  } catch (const std::exception& ex) {
    unreadable("step", ex.what());
  }
  return s;
}

}  // namespace apm::app::render
