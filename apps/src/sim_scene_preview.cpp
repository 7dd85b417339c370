#include "apm/app/sim_scene_preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "apm/io/config_json.hpp"
#include "apm/io/png.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/robot/camera_velocity_controller.hpp"
#include "apm/robot/head_pointing.hpp"
#include "apm/server/api_error.hpp"
#include "apm/sim/mesh_primitives.hpp"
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

// A mesh the pick ray may hit, with its bounds (a ray missing them skips its triangles).
struct Solid {
  core::TriangleMesh mesh_W;
  core::Aabb bounds_W;
  Surface surface = Surface::Object;
  int object = -1;  // into scene.objects for Surface::Object
};

core::Aabb boundsOf(const core::TriangleMesh& m) {
  core::Aabb b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
               Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Eigen::Vector3f& v : m.vertices) b.extend(v.cast<double>());
  return b;
}

Solid solid(core::TriangleMesh mesh_W, Surface surface, int object = -1) {
  Solid s{std::move(mesh_W), {}, surface, object};
  s.bounds_W = boundsOf(s.mesh_W);
  return s;
}

// The episode runner's start: distance_m from the rough target along the scene's start bearing,
// facing the target.
core::Pose2 firstBase(const core::Aabb& rough_W, const sim::Scene& scene, double distance_m) {
  const Eigen::Vector2d target = rough_W.center().head<2>();
  Eigen::Vector2d away = scene.robot_start.position() - target;
  if (away.norm() < 1e-9) away = Eigen::Vector2d::UnitX();
  const Eigen::Vector2d p = target + distance_m * away.normalized();
  return {p.x(), p.y(), std::atan2(-away.y(), -away.x())};
}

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

// Vertex clustering: vertices in one grid cell merge into their mean; triangles that collapse
// or repeat are dropped. The cell grows until at most max_triangles remain.
core::TriangleMesh clustered(const core::TriangleMesh& m, std::size_t max_triangles) {
  if (m.triangles.size() <= max_triangles) return m;
  const core::Aabb b = boundsOf(m);
  for (double cell = b.size().norm() / 256.0;; cell *= 1.25) {
    using Key = std::tuple<long, long, long>;
    std::map<Key, int> index;
    std::vector<int> of(m.vertices.size());
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> count;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Eigen::Vector3d q = (m.vertices[i].cast<double>() - b.min_m) / cell;
      const Key key{std::lround(std::floor(q.x())), std::lround(std::floor(q.y())), std::lround(std::floor(q.z()))};
      const auto [it, fresh] = index.try_emplace(key, static_cast<int>(sum.size()));
      if (fresh) {
        sum.emplace_back(Eigen::Vector3d::Zero());
        count.push_back(0);
      }
      of[i] = it->second;
      sum[static_cast<std::size_t>(it->second)] += m.vertices[i].cast<double>();
      ++count[static_cast<std::size_t>(it->second)];
    }
    core::TriangleMesh out;
    for (std::size_t k = 0; k < sum.size(); ++k) out.vertices.push_back((sum[k] / static_cast<double>(count[k])).cast<float>());
    std::map<std::array<int, 3>, bool> seen;
    for (const Eigen::Vector3i& t : m.triangles) {
      const Eigen::Vector3i c(of[std::size_t(t[0])], of[std::size_t(t[1])], of[std::size_t(t[2])]);
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
      std::array<int, 3> sorted{c[0], c[1], c[2]};
      std::sort(sorted.begin(), sorted.end());
      if (!seen.emplace(sorted, true).second) continue;
      out.triangles.push_back(c);
    }
    if (out.triangles.size() <= max_triangles) return out;
  }
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain: the convex hull of the vertices' xy, counter-clockwise, without
// collinear points.
std::vector<Eigen::Vector2d> footprint(const core::TriangleMesh& m) {
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3f& v : m.vertices) p.emplace_back(v.x(), v.y());
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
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
  const core::Aabb b = boundsOf(mesh_W);
  return {{"index", i},
          {"id", scene.objects[i].model_id},
          {"is_target", static_cast<int>(i) == scene.target_index},
          {"footprint_m", xy(footprint(mesh_W))},
          {"z_min_m", rounded(b.min_m.z())},
          {"z_max_m", rounded(b.max_m.z())},
          {"center_m", roundedVec3(b.center())},
          {"aabb", {{"min_m", roundedVec3(b.min_m)}, {"max_m", roundedVec3(b.max_m)}}},
          {"mesh", meshJson(clustered(mesh_W, max_triangles))}};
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
  robot::HeadBaseState head;        // the first view's base, torso and head
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  std::vector<Solid> solids;        // objects (scene order), table, obstacles, floor
  std::string geometry_json;
};

namespace {

std::vector<Solid> solidsOf(const sim::Scene& s) {
  std::vector<Solid> out;
  const std::vector<core::TriangleMesh> objects = sim::objectWorldMeshes(s);
  for (std::size_t i = 0; i < objects.size(); ++i) out.push_back(solid(objects[i], Surface::Object, static_cast<int>(i)));
  for (const sim::OrientedBox& b : s.table.boxes())
    out.push_back(solid(sim::makeBoxMesh(b.size_m).transformed(b.T_W_B), Surface::Table));
  for (const sim::FloorObstacle& o : s.obstacles) {
    const sim::OrientedBox b = o.box();
    out.push_back(solid(sim::makeBoxMesh(b.size_m).transformed(b.T_W_B), Surface::Obstacle));
  }
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(s.robot_start.x_m, s.robot_start.y_m, 0.0);
  out.push_back(solid(sim::makePlaneMesh(s.floor_size_m).transformed(floor), Surface::Floor));
  return out;
}

std::string geometryOf(const SimScenePreview::Model& m, const SimScenePreviewConfig& config) {
  const sim::Scene& s = m.episode.scene;
  nlohmann::json objects = nlohmann::json::array();
  for (const Solid& solid : m.solids)
    if (solid.surface == Surface::Object)
      objects.push_back(objectJson(s, static_cast<std::size_t>(solid.object), solid.mesh_W, config.max_object_triangles));
  nlohmann::json obstacles = nlohmann::json::array();
  for (const sim::FloorObstacle& o : s.obstacles) obstacles.push_back({{"footprint_m", xy(boxCorners(o.box()))}, {"height_m", o.size_m.z()}});
  const core::CameraConfig& c = m.episode.camera;
  const nlohmann::json camera{{"base", io::toJson(m.head.base)},
                              {"torso_m", m.head.torso_m},
                              {"pan_rad", m.head.pan_rad},
                              {"tilt_rad", m.head.tilt_rad},
                              {"look_at_m", vec3(m.episode.rough_W.center())},
                              {"T_W_C", io::poseToJson(m.T_W_C)},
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

// Slab test: does the ray o + t d (t >= 0) meet the box before t_max?
bool rayMeetsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const core::Aabb& b, double t_max) {
  double lo = 0.0;
  double hi = t_max;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < b.min_m[i] || o[i] > b.max_m[i]) return false;
      continue;
    }
    double t0 = (b.min_m[i] - o[i]) / d[i];
    double t1 = (b.max_m[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  return true;
}

// Moller-Trumbore, two-sided; the ray's t of the hit or infinity.
double rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return kInf;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return kInf;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return kInf;
  const double t = e2.dot(q) / det;
  return t > 0.0 ? t : kInf;
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  const Solid* solid = nullptr;
};

Hit castRay(const std::vector<Solid>& solids, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit best;
  for (const Solid& s : solids) {
    if (!rayMeetsBox(o, d, s.bounds_W, best.t)) continue;
    const auto& v = s.mesh_W.vertices;
    for (const Eigen::Vector3i& tri : s.mesh_W.triangles) {
      const double t = rayTriangle(o, d, v[std::size_t(tri[0])].cast<double>(), v[std::size_t(tri[1])].cast<double>(),
                                   v[std::size_t(tri[2])].cast<double>());
      if (t < best.t) best = {t, &s};
    }
  }
  return best;
}

}  // namespace

std::string SimScenePreviewConfig::validate() const {
  std::string err;
  if (max_pending < 1 || max_pending > 1024) err += "max_pending must be in [1, 1024]; ";
  if (cached_scenes < 1 || cached_scenes > 256) err += "cached_scenes must be in [1, 256]; ";
  if (max_object_triangles < 12 || max_object_triangles > 1000000) err += "max_object_triangles must be in [12, 1e6]; ";
  if (!(start_distance_m >= 0.5 && start_distance_m <= 5.0)) err += "start_distance_m must be in [0.5, 5]; ";
  if (!(torso_m >= 0.0 && torso_m <= 0.35)) err += "torso_m must be in [0, 0.35]; ";
  if (const std::string e = camera.validate(); !e.empty()) err.append("camera: ").append(e).append("; ");
  if (!(color_far_m > camera.near_m && color_far_m <= 1000.0)) err += "color_far_m must be in (camera.near_m, 1000]; ";
  return err;
}

struct SimScenePreview::Job {
  std::shared_ptr<const Model> model;
  std::string image;
  int width_px = 0;
  int height_px = 0;
  std::promise<sim::RgbImage> done;
};

// What lives on the render thread: the colour renderer and the head camera's depth renderer.
struct SimScenePreview::Worker {
  explicit Worker(const SimScenePreviewConfig& config) : config_(config) {}

  sim::RgbImage draw(const Job& job) {
    const Model& m = *job.model;
    if (job.image == "depth") {
      render::Step first;
      first.T_W_C = m.T_W_C;
      first.base_W = m.head.base;
      return render::drawDepth(r_, m.episode, first, job.width_px, job.height_px);
    }
    sim::DrawList d;
    d.triangles.push_back(m.episode.world);
    return r_.color.render(scaledCamera(m.episode.camera, job.width_px, job.height_px, config_.color_far_m), m.T_W_C, d);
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
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  thread_ = std::thread([this, &started] {
    try {
      worker_ = std::make_unique<Worker>(config_);
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    started.set_value();
    loop();
  });
  try {
    ready.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

SimScenePreview::~SimScenePreview() {
  std::deque<std::shared_ptr<Job>> refused;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    refused.swap(queue_);
  }
  for (const auto& job : refused)
    job->done.set_exception(std::make_exception_ptr(server::ApiError(503, "unavailable", "the preview is shutting down")));
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SimScenePreview::loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) break;  // stopping, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    sim::RgbImage img;
    std::exception_ptr error;
    try {
      img = worker_->draw(*job);
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      --pending_;
    }
    if (error)
      job->done.set_exception(error);
    else
      job->done.set_value(std::move(img));
  }
  worker_.reset();  // GL contexts are destroyed on the thread that made them
}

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
  m->head.base = firstBase(m->episode.rough_W, s, config_.start_distance_m);
  m->head.torso_m = config_.torso_m;
  // A target out of the head's range keeps the clamped best effort, as the episode does.
  const robot::HeadPointingResult pointed = robot::pointHead(*tiago, m->head.base, m->head.torso_m, m->episode.rough_W.center());
  m->head.pan_rad = pointed.pan_rad;
  m->head.tilt_rad = pointed.tilt_rad;
  m->T_W_C = tiago->T_W_C(m->head.base, m->head.torso_m, m->head.pan_rad, m->head.tilt_rad);
  m->solids = solidsOf(s);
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
  auto job = std::make_shared<Job>();
  job->model = model(scene);
  job->image = image;
  job->width_px = width_px;
  job->height_px = height_px;
  std::future<sim::RgbImage> result = job->done.get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || pending_ >= config_.max_pending)
      throw server::ApiError(503, "unavailable",
                             std::string("preview busy: ").append(std::to_string(pending_)).append(" pictures under way; try again"));
    queue_.push_back(job);
    ++pending_;
  }
  cv_.notify_one();
  const sim::RgbImage img = result.get();  // rethrows the drawing's error
  return io::encodePng(img.width_px, img.height_px, io::PngColor::Rgb8, img.rgb);  // off the GL thread
}

nlohmann::json SimScenePreview::pick(const nlohmann::json& scene, const server::PreviewPixel& pixel) {
  server::checkPreviewPixel(pixel);
  const std::shared_ptr<const Model> m = model(scene);
  const core::CameraConfig camera = scaledCamera(m->episode.camera, pixel.width_px, pixel.height_px, config_.color_far_m);
  const Eigen::Vector3d d = m->T_W_C.linear() * camera.intrinsics.pixelRay(pixel.u_px, pixel.v_px);
  const Eigen::Vector3d o = m->T_W_C.translation();
  const Hit hit = castRay(m->solids, o, d);
  nlohmann::json out{{"object_index", nullptr}, {"id", nullptr}, {"point_m", nullptr}, {"is_target", false}, {"surface", nullptr}};
  if (!hit.solid) return out;
  out["point_m"] = vec3(o + hit.t * d);
  out["surface"] = surfaceName(hit.solid->surface);
  if (hit.solid->surface == Surface::Object) {
    const int k = hit.solid->object;
    out["object_index"] = k;
    out["id"] = m->episode.scene.objects[static_cast<std::size_t>(k)].model_id;
    out["is_target"] = k == m->episode.scene.target_index;
  }
  return out;
}

}  // namespace apm::app
