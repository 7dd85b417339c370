#include "apm/app/sim_scene_preview.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "apm/experiments/first_view.hpp"
#include "apm/io/config_json.hpp"
#include "apm/io/png.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/mesh_primitives.hpp"
#include "gl_job_thread.hpp"
#include "scene_mesh_ops.hpp"
#include "sim_step_renderer_views.hpp"

namespace apm::app {
namespace {

enum class Surface { Object, Table, Obstacle, Floor };

const char* surfaceName(Surface s) {
  switch (s) {
    case Surface::Object: return "object";
    case Surface::Table: return "table";
    case Surface::Obstacle: return "obstacle";
    case Surface::Floor: return "floor";
  }
  return "object";
}

// What a mesh the pick ray may hit is (the meshes themselves sit beside, in the same order).
struct Solid {
  Surface surface = Surface::Object;
  int object = -1;  // into scene.objects for Surface::Object
};

// The camera of a w x h picture covering the head camera's field of view (see scene_preview.hpp).
core::CameraConfig scaledCamera(const core::CameraConfig& c, int w, int h, double far_m) {
  core::CameraConfig out = c;
  const double sx = static_cast<double>(w) / c.intrinsics.width_px;
  const double sy = static_cast<double>(h) / c.intrinsics.height_px;
  out.intrinsics.width_px = w;
  out.intrinsics.height_px = h;
  out.intrinsics.fx_px = c.intrinsics.fx_px * sx;
  out.intrinsics.fy_px = c.intrinsics.fy_px * sy;
  out.intrinsics.cx_px = (c.intrinsics.cx_px + 0.5) * sx - 0.5;
  out.intrinsics.cy_px = (c.intrinsics.cy_px + 0.5) * sy - 0.5;
  out.far_m = far_m;
  return out;
}

// Coordinates go out rounded to 0.1 mm: shorter text, far below what a view can show.
double rounded(double x) { return std::round(x * 1e4) / 1e4; }

nlohmann::json xy(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::Vector2d& q : points) out.push_back({rounded(q.x()), rounded(q.y())});
  return out;
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json roundedVec3(const Eigen::Vector3d& v) { return {rounded(v.x()), rounded(v.y()), rounded(v.z())}; }

// The four corners of a box's footprint (its frame turns about z only), counter-clockwise.
std::vector<Eigen::Vector2d> boxCorners(const sim::OrientedBox& b) {
  std::vector<Eigen::Vector2d> out;
  const Eigen::Vector3d h = 0.5 * b.size_m;
  for (const auto& [sx, sy] : {std::pair{-1.0, -1.0}, std::pair{1.0, -1.0}, std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}})
    out.push_back((b.T_W_B * Eigen::Vector3d(sx * h.x(), sy * h.y(), 0.0)).head<2>());
  return out;
}

nlohmann::json meshJson(const core::TriangleMesh& m) {
  std::vector<double> vertices;
  vertices.reserve(3 * m.vertices.size());
  for (const Eigen::Vector3f& v : m.vertices)
    for (int i = 0; i < 3; ++i) vertices.push_back(rounded(v[i]));
  std::vector<int> triangles;
  triangles.reserve(3 * m.triangles.size());
  for (const Eigen::Vector3i& t : m.triangles)
    for (int i = 0; i < 3; ++i) triangles.push_back(t[i]);
  return {{"vertices_m", vertices}, {"triangles", triangles}};
}

nlohmann::json objectJson(const sim::Scene& scene, std::size_t i, const core::TriangleMesh& mesh_W,
                          std::size_t max_triangles) {
  const core::Aabb b = meshBounds(mesh_W);
  return {{"index", i},
          {"id", scene.objects[i].model_id},
          {"is_target", static_cast<int>(i) == scene.target_index},
          {"footprint_m", xy(footprintXy(mesh_W))},
          {"z_min_m", rounded(b.min_m.z())},
          {"z_max_m", rounded(b.max_m.z())},
          {"center_m", roundedVec3(b.center())},
          {"aabb", {{"min_m", roundedVec3(b.min_m)}, {"max_m", roundedVec3(b.max_m)}}},
          {"mesh", meshJson(clusteredMesh(mesh_W, max_triangles))}};
}

nlohmann::json intrinsicsJson(const core::CameraIntrinsics& k) {
  return {{"fx_px", k.fx_px}, {"fy_px", k.fy_px}, {"cx_px", k.cx_px},
          {"cy_px", k.cy_px}, {"width_px", k.width_px}, {"height_px", k.height_px}};
}

// What parseEpisode reads an episode from, for a scene no episode has run on yet: the scene as
// the request, the preview's camera in the record's config (the TSDF is not drawn here).
server::RenderInput episodeInputOf(const nlohmann::json& scene, const core::CameraConfig& camera) {
  server::RenderInput in;
  in.request = {{"scene", scene}};
  const nlohmann::json config{{"camera", io::toJson(camera)},
                              {"policy", {{"perception", {{"tsdf", io::toJson(core::TsdfVolume::Config{})}}}}}};
  in.result = {{"config_json", config.dump()}};
  return in;
}

}  // namespace

// One scene as the preview keeps it: immutable once built, shared by every thread.
struct SimScenePreview::Model {
  std::string key;                  // the scene's JSON text
  render::EpisodeModel episode;     // scene, rough box, camera, shaded world, depth mesh
  experiments::FirstView first;     // the first view's base, torso, head and camera
  std::vector<Solid> solids;        // objects (scene order), table, obstacles, floor
  std::vector<BoundedMesh> meshes;  // the solids' world-frame meshes, in the same order
  std::string geometry_json;
};

namespace {

// The solids a pick may hit and their meshes: objects (scene order), table, obstacles, floor.
void addSolids(const sim::Scene& s, SimScenePreview::Model& m) {
  const auto add = [&m](core::TriangleMesh mesh_W, Surface surface, int object = -1) {
    m.solids.push_back({surface, object});
    m.meshes.push_back(bounded(std::move(mesh_W)));
  };
  const std::vector<core::TriangleMesh> objects = sim::objectWorldMeshes(s);
  for (std::size_t i = 0; i < objects.size(); ++i) add(objects[i], Surface::Object, static_cast<int>(i));
  for (const sim::OrientedBox& b : s.table.boxes()) add(worldBoxMesh(b), Surface::Table);
  for (const sim::FloorObstacle& o : s.obstacles) add(worldBoxMesh(o.box()), Surface::Obstacle);
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(s.robot_start.x_m, s.robot_start.y_m, 0.0);
  add(sim::makePlaneMesh(s.floor_size_m).transformed(floor), Surface::Floor);
}

std::string geometryOf(const SimScenePreview::Model& m, const SimScenePreviewConfig& config) {
  const sim::Scene& s = m.episode.scene;
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < m.solids.size(); ++i)
    if (m.solids[i].surface == Surface::Object)
      objects.push_back(objectJson(s, static_cast<std::size_t>(m.solids[i].object), m.meshes[i].mesh_W,
                                   config.max_object_triangles));
  nlohmann::json obstacles = nlohmann::json::array();
  for (const sim::FloorObstacle& o : s.obstacles) obstacles.push_back({{"footprint_m", xy(boxCorners(o.box()))}, {"height_m", o.size_m.z()}});
  const core::CameraConfig& c = m.episode.camera;
  const robot::HeadBaseState& head = m.first.head;
  const nlohmann::json camera{{"base", io::toJson(head.base)},
                              {"torso_m", head.torso_m},
                              {"pan_rad", head.pan_rad},
                              {"tilt_rad", head.tilt_rad},
                              {"look_at_m", vec3(m.episode.rough_W.center())},
                              {"T_W_C", io::poseToJson(m.first.T_W_C)},
                              {"intrinsics", intrinsicsJson(c.intrinsics)},
                              {"near_m", c.near_m},
                              {"far_m", c.far_m}};
  const nlohmann::json g{
      {"table", {{"footprint_m", xy(boxCorners(s.table.boxes().front()))}, {"top_z_m", s.table.T_W_T().translation().z()}}},
      {"objects", objects},
      {"obstacles", obstacles},
      {"robot_start", io::toJson(s.robot_start)},
      {"target_rough_box", {{"min_m", vec3(s.target_rough_box.min_m)}, {"max_m", vec3(s.target_rough_box.max_m)}}},
      {"camera", camera}};
  return g.dump();
}

}  // namespace

std::string SimScenePreviewConfig::validate() const {
  std::string err;
  if (max_pending < 1 || max_pending > 1024) err += "max_pending must be in [1, 1024]; ";
  if (cached_scenes < 1 || cached_scenes > 256) err += "cached_scenes must be in [1, 256]; ";
  if (max_object_triangles < 12 || max_object_triangles > 1000000) err += "max_object_triangles must be in [12, 1e6]; ";
  if (const std::string e = runner.validate(); !e.empty()) err.append("runner: ").append(e);
  if (const std::string e = camera.validate(); !e.empty()) err.append("camera: ").append(e).append("; ");
  if (!(color_far_m > camera.near_m && color_far_m <= 1000.0)) err += "color_far_m must be in (camera.near_m, 1000]; ";
  return err;
}

// What lives on the render thread: the colour renderer and the head camera's depth renderer.
struct SimScenePreview::Worker {
  explicit Worker(const SimScenePreviewConfig& config) : config_(config) {}

  sim::RgbImage draw(const Model& m, const std::string& image, int width_px, int height_px) {
    if (image == "depth") {
      render::Step first;
      first.T_W_C = m.first.T_W_C;
      first.base_W = m.first.head.base;
      return render::drawDepth(r_, m.episode, first, width_px, height_px);
    }
    sim::DrawList d;
    d.triangles.push_back(m.episode.world);
    return r_.color.render(scaledCamera(m.episode.camera, width_px, height_px, config_.color_far_m), m.first.T_W_C, d);
  }

 private:
  SimScenePreviewConfig config_;
  render::Renderers r_;
};

SimScenePreview::SimScenePreview(RobotModelSource model, SimScenePreviewConfig config)
    : model_source_(std::move(model)), config_(std::move(config)) {
  if (!model_source_) throw std::invalid_argument("SimScenePreview: no robot model source");
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument(std::string("SimScenePreviewConfig: ").append(err));
  thread_ = std::make_unique<GlJobThread>(GlJobThreadConfig{config_.max_pending, "preview", "pictures"},
                                          [this] { worker_ = std::make_unique<Worker>(config_); },
                                          [this] { worker_.reset(); });
}

// The thread goes first: it refuses what waits and destroys the worker on the render thread.
SimScenePreview::~SimScenePreview() { thread_.reset(); }

std::size_t SimScenePreview::pending() const { return thread_->pending(); }

std::shared_ptr<const robot::TiagoModel> SimScenePreview::robotModel() {
  std::lock_guard lock(model_mutex_);
  if (robot_) return robot_;
  std::string why = "no model";
  try {
    robot_ = model_source_();
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (!robot_)
    throw server::ApiError(503, "unavailable", std::string("the robot model is not available: ").append(why));
  return robot_;
}

std::shared_ptr<const SimScenePreview::Model> SimScenePreview::model(const nlohmann::json& scene) {
  std::string key = scene.dump();
  {
    std::lock_guard lock(model_mutex_);
    const auto it = std::find_if(cache_.begin(), cache_.end(), [&](const auto& m) { return m->key == key; });
    if (it != cache_.end()) {
      cache_.splice(cache_.begin(), cache_, it);
      return cache_.front();
    }
  }
  // Built outside the lock: two threads may build the same scene once each, both identical.
  const std::shared_ptr<const robot::TiagoModel> tiago = robotModel();
  auto m = std::make_shared<Model>();
  m->episode = render::parseEpisode(episodeInputOf(scene, config_.camera));
  m->key = std::move(key);
  const sim::Scene& s = m->episode.scene;
  m->first = experiments::firstView(*tiago, s, m->episode.rough_W, config_.runner);
  addSolids(s, *m);
  m->geometry_json = geometryOf(*m, config_);
  std::lock_guard lock(model_mutex_);
  cache_.push_front(std::move(m));
  while (cache_.size() > config_.cached_scenes) cache_.pop_back();
  return cache_.front();
}

std::string SimScenePreview::geometryJson(const nlohmann::json& scene) { return model(scene)->geometry_json; }

std::vector<std::uint8_t> SimScenePreview::cameraPng(const nlohmann::json& scene, const std::string& image,
                                                     int width_px, int height_px) {
  server::checkPreviewImage(image);
  server::checkPreviewSize(width_px, height_px);
  const std::shared_ptr<const Model> m = model(scene);
  sim::RgbImage img;
  thread_->run([&] { img = worker_->draw(*m, image, width_px, height_px); });
  return io::encodePng(img.width_px, img.height_px, io::PngColor::Rgb8, img.rgb);  // off the GL thread
}

nlohmann::json SimScenePreview::pick(const nlohmann::json& scene, const server::PreviewPixel& pixel) {
  server::checkPreviewPixel(pixel);
  const std::shared_ptr<const Model> m = model(scene);
  const core::CameraConfig camera = scaledCamera(m->episode.camera, pixel.width_px, pixel.height_px, config_.color_far_m);
  const Eigen::Vector3d d = m->first.T_W_C.linear() * camera.intrinsics.pixelRay(pixel.u_px, pixel.v_px);
  const Eigen::Vector3d o = m->first.T_W_C.translation();
  const RayHit hit = nearestRayHit(m->meshes, o, d);
  nlohmann::json out{{"object_index", nullptr}, {"id", nullptr}, {"point_m", nullptr}, {"is_target", false}, {"surface", nullptr}};
  if (hit.mesh < 0) return out;
  const Solid& solid = m->solids[static_cast<std::size_t>(hit.mesh)];
  out["point_m"] = vec3(o + hit.t * d);
  out["surface"] = surfaceName(solid.surface);
  if (solid.surface == Surface::Object) {
    const int k = solid.object;
    out["object_index"] = k;
    out["id"] = m->episode.scene.objects[static_cast<std::size_t>(k)].model_id;
    out["is_target"] = k == m->episode.scene.target_index;
  }
  return out;
}

}  // namespace apm::app
