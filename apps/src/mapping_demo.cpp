#include "apm/app/mapping_demo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "apm/app/robot_data.hpp"
#include "apm/core/mesh_distance.hpp"
#include "apm/core/random.hpp"
#include "apm/core/surface_extraction.hpp"
#include "apm/core/vgn_grid.hpp"
#include "apm/io/config_json.hpp"
#include "apm/io/json_field_reader.hpp"
#include "apm/io/npz.hpp"
#include "apm/io/ply.hpp"
#include "apm/io/png.hpp"
#include "apm/io/tsdf_io.hpp"
#include "apm/robot/head_pointing.hpp"
#include "apm/robot/tiago_model.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kFootprintRadius_m = 0.27;  // TIAGo++ base (PMB2)

// Distance in xy from p to an oriented box's footprint (0 inside).
double footprintDistance(const sim::OrientedBox& box, const Eigen::Vector2d& p_W) {
  const Eigen::Vector3d p_B = box.T_W_B.inverse() * Eigen::Vector3d(p_W.x(), p_W.y(), 0.0);
  const Eigen::Vector2d half = 0.5 * box.size_m.head<2>();
  const Eigen::Vector2d outside = (p_B.head<2>().cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

// Base poses on the circle through the start around the target, facing it; the arc turns to
// whichever side keeps the footprint clear of the scene's boxes (the simulator's truth: the demo
// drives a scripted arc, it does not plan).
std::vector<core::Pose2> arcBasePoses(const MappingDemoConfig& config, const sim::Scene& scene,
                                      const Eigen::Vector2d& target_xy) {
  const Eigen::Vector2d start = scene.robot_start.position();
  const Eigen::Vector2d rel = start - target_xy;
  const double radius = rel.norm();
  const double bearing0 = std::atan2(rel.y(), rel.x());
  const auto boxes = sim::obstacleBoxes(scene, true);
  for (const double side : {1.0, -1.0}) {
    std::vector<core::Pose2> poses;
    bool clear = true;
    for (int i = 0; i < config.view_count; ++i) {
      const double frac = config.view_count == 1 ? 0.0 : double(i) / (config.view_count - 1);
      const double a = bearing0 + side * config.arc_span_rad * frac;
      const Eigen::Vector2d p = target_xy + radius * Eigen::Vector2d(std::cos(a), std::sin(a));
      for (const auto& box : boxes)
        if (footprintDistance(box, p) < kFootprintRadius_m + config.base_clearance_m) clear = false;
      poses.push_back({p.x(), p.y(), core::wrapAngle(a + std::numbers::pi)});
    }
    if (clear) return poses;
  }
  throw std::runtime_error("no collision-free arc of " + std::to_string(config.arc_span_rad) +
                           " rad around the target on either side");
}

std::string viewName(const char* prefix, std::size_t i, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%02zu%s", prefix, i, ext);
  return buf;
}

nlohmann::json poseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {{"position_m", {t.x(), t.y(), t.z()}}, {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

void scoreNavigation(const core::OccupancyGrid& grid, const sim::Scene& scene,
                     MappingDemoResult& result) {
  const auto boxes = sim::obstacleBoxes(scene, true);
  const double cell = grid.cellSize_m();
  std::size_t blocked_seen = 0, blocked_hit = 0;
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix) {
      const Eigen::Vector2d c = grid.cellCentre_W(ix, iy);
      double d = 1e9;
      for (const auto& box : boxes) d = std::min(d, footprintDistance(box, c));
      const core::CellState s = grid.at(ix, iy);
      if (d == 0.0 && s != core::CellState::Unknown) {
        ++blocked_seen;
        if (s == core::CellState::Occupied) ++blocked_hit;
      }
      if (s == core::CellState::Occupied && d > cell) ++result.false_occupied_cells;
    }
  result.obstacle_recall = blocked_seen ? double(blocked_hit) / double(blocked_seen) : 0.0;
}

}  // namespace

std::string MappingDemoConfig::validate() const {
  std::string err;
  if (const auto e = scene.validate(); !e.empty()) err += "scene: " + e;
  if (const auto e = camera.validate(); !e.empty()) err += "camera: " + e;
  if (const auto e = tsdf.validate(); !e.empty()) err += "tsdf: " + e;
  if (const auto e = navigation.validate(); !e.empty()) err += "navigation: " + e;
  if (view_count < 1 || view_count > 360) err += "view_count must be in [1, 360]; ";
  if (!(arc_span_rad >= 0.0 && arc_span_rad <= 2.0 * std::numbers::pi)) err += "arc_span_rad must be in [0, 2 pi]; ";
  if (!(torso_m >= 0.0 && torso_m <= 0.35)) err += "torso_m must be in [0, 0.35]; ";
  if (!(base_clearance_m >= 0.0 && base_clearance_m <= 1.0)) err += "base_clearance_m must be in [0, 1]; ";
  if (occupancy_png_scale < 1 || occupancy_png_scale > 32) err += "occupancy_png_scale must be in [1, 32]; ";
  return err;
}

MappingDemoConfig mappingDemoConfigFromJson(const nlohmann::json& j) {
  MappingDemoConfig c;
  io::FieldReader r(j, "demo");
  if (const auto* s = r.find("scene")) {
    io::FieldReader rs(*s, "demo.scene");
    std::string kind = sim::sceneKindName(c.scene.kind);
    rs.string("kind", kind);
    try {
      c.scene.kind = sim::sceneKindFromName(kind);
    } catch (const std::invalid_argument& e) {
      rs.fail("kind", e.what());
    }
    rs.uint64("seed", c.scene.seed);
    rs.number("table_distance_m", c.scene.table_distance_m);
    rs.finish();
  }
  if (const auto* v = r.find("camera")) io::fromJson(*v, c.camera);
  if (const auto* v = r.find("tsdf")) io::fromJson(*v, c.tsdf);
  if (const auto* v = r.find("navigation")) io::fromJson(*v, c.navigation);
  if (const auto* n = r.find("noise")) {
    io::FieldReader rn(*n, "demo.noise");
    rn.boolean("enabled", c.noise.enabled);
    rn.number("axial_base_m", c.noise.axial_base_m);
    rn.number("axial_quadratic_per_m", c.noise.axial_quadratic_per_m);
    rn.number("axial_offset_m", c.noise.axial_offset_m);
    rn.number("dropout_probability", c.noise.dropout_probability);
    if (c.noise.dropout_probability < 0.0 || c.noise.dropout_probability > 1.0)
      rn.fail("dropout_probability", "must be in [0, 1]");
    rn.finish();
  }
  r.integer("view_count", c.view_count);
  r.number("arc_span_rad", c.arc_span_rad);
  r.number("torso_m", c.torso_m);
  r.number("base_clearance_m", c.base_clearance_m);
  r.integer("occupancy_png_scale", c.occupancy_png_scale);
  r.finish();
  r.validate(c.validate());
  return c;
}

nlohmann::json toJson(const MappingDemoConfig& c) {
  return {{"scene",
           {{"kind", sim::sceneKindName(c.scene.kind)},
            {"seed", c.scene.seed},
            {"table_distance_m", c.scene.table_distance_m}}},
          {"camera", io::toJson(c.camera)},
          {"tsdf", io::toJson(c.tsdf)},
          {"navigation", io::toJson(c.navigation)},
          {"noise",
           {{"enabled", c.noise.enabled},
            {"axial_base_m", c.noise.axial_base_m},
            {"axial_quadratic_per_m", c.noise.axial_quadratic_per_m},
            {"axial_offset_m", c.noise.axial_offset_m},
            {"dropout_probability", c.noise.dropout_probability}}},
          {"view_count", c.view_count},
          {"arc_span_rad", c.arc_span_rad},
          {"torso_m", c.torso_m},
          {"base_clearance_m", c.base_clearance_m},
          {"occupancy_png_scale", c.occupancy_png_scale}};
}

MappingDemoResult runMappingDemo(const MappingDemoConfig& config,
                                 const std::filesystem::path& out_dir) {
  if (const auto err = config.validate(); !err.empty())
    throw std::invalid_argument("demo config: " + err);
  std::filesystem::create_directories(out_dir);
  MappingDemoResult result;
  auto write = [&](const std::string& name) {
    result.files.push_back(name);
    return (out_dir / name).string();
  };

  result.scene = sim::generateScene(config.scene);
  const sim::Scene& scene = result.scene;
  sim::saveSceneJson(scene, write("scene.json"));

  // The robot knows only the rough target box; the TSDF sits on it as in the reference.
  const core::Aabb& rough = scene.target_rough_box;
  core::TsdfVolume tsdf(config.tsdf, core::TsdfVolume::originForTarget(
                                         rough.center(), rough.min_m.z(), config.tsdf.size_m));
  core::NavigationMap::Config nav_config = config.navigation;
  nav_config.centre_W = rough.center().head<2>();
  core::NavigationMap navigation(nav_config);
  navigation.markFree(scene.robot_start.position(), kFootprintRadius_m);

  const core::TriangleMesh world = sim::sceneWorldMesh(scene);
  sim::DepthRenderer renderer(config.camera);
  renderer.setScene(world);
  // The camera follows from the TIAGo++ model (URDF): base + torso + head pointed at the target.
  const auto loaded = loadRobotModel(resolveDataPaths());
  const robot::TiagoModel& model = *loaded;
  robot::HeadPointingConfig pointing;
  pointing.intrinsics = config.camera.intrinsics;
  core::Rng noise_rng(config.scene.seed ^ 0x6e6f697365ULL);  // "noise": its own stream

  nlohmann::json views_json = nlohmann::json::array();
  const auto bases = arcBasePoses(config, scene, rough.center().head<2>());
  for (std::size_t i = 0; i < bases.size(); ++i) {
    ViewRecord view;
    view.base = bases[i];
    view.torso_m = config.torso_m;
    const auto pointed = robot::pointHead(model, view.base, view.torso_m, rough.center(), pointing);
    if (!pointed.ok())
      throw std::runtime_error("view " + std::to_string(i) + ": cannot look at the target: " +
                               pointed.reason);
    view.pan_rad = pointed.pan_rad;
    view.tilt_rad = pointed.tilt_rad;
    view.T_W_C = model.T_W_C(view.base, view.torso_m, view.pan_rad, view.tilt_rad);

    auto t0 = Clock::now();
    core::DepthImage depth = renderer.render(view.T_W_C);
    sim::applyDepthNoise(depth, config.noise, noise_rng);
    view.render_ms = msSince(t0);
    view.valid_pixels = static_cast<std::size_t>(
        std::count_if(depth.depth_m.begin(), depth.depth_m.end(), [](float d) { return d > 0.0f; }));

    t0 = Clock::now();
    tsdf.integrate(depth, config.camera.intrinsics, view.T_W_C);
    view.tsdf_ms = msSince(t0);
    t0 = Clock::now();
    navigation.integrate(depth, config.camera.intrinsics, view.T_W_C);
    view.navigation_ms = msSince(t0);

    io::writeDepthPng16(write(viewName("depth", i, ".png")), depth);
    io::writeDepthPreviewPng(write(viewName("depth", i, "_preview.png")), depth,
                             config.camera.near_m, config.camera.far_m);
    views_json.push_back({{"index", i},
                          {"base", {{"x_m", view.base.x_m}, {"y_m", view.base.y_m},
                                    {"yaw_rad", view.base.yaw_rad}}},
                          {"torso_m", view.torso_m},
                          {"pan_rad", view.pan_rad},
                          {"tilt_rad", view.tilt_rad},
                          {"T_W_C", poseJson(view.T_W_C)},
                          {"valid_pixels", view.valid_pixels}});
    result.views.push_back(view);
  }
  io::writeJsonFile(write("views.json"),
                    {{"camera", io::toJson(config.camera)}, {"views", views_json}});

  // Exports: our raw TSDF grid (tsdf.npy, [-1, 1], unobserved -1), VGN's network input
  // (vgn_grid.npz, key "grid", (1, r, r, r), (tsdf + 1) / 2 or 0), the surface, the navigation map.
  io::saveTsdf(tsdf, write("tsdf.npy"));
  result.files.push_back("tsdf.json");
  const auto r = static_cast<std::size_t>(tsdf.resolution());
  io::writeNpz(write("vgn_grid.npz"), {{"grid", io::NpyArray{{1, r, r, r}, core::vgnGrid(tsdf)}}});
  const core::TriangleMesh surface = core::extractSurfaceMesh(tsdf);
  io::writePly(write("tsdf_mesh.ply"), surface);
  const core::PointCloud points = core::extractSurfacePoints(tsdf);
  io::writePly(write("tsdf_points.ply"), points);
  const core::OccupancyGrid grid = navigation.grid();
  io::writeOccupancyPng(write("navmap.png"), grid, config.occupancy_png_scale);

  result.tsdf_voxels = tsdf.voxelCount();
  result.tsdf_observed_voxels = tsdf.observedCount();
  result.surface_vertices = surface.vertices.size();
  result.surface_triangles = surface.triangles.size();
  result.surface_points = points.points.size();
  result.cells_free = grid.count(core::CellState::Free);
  result.cells_occupied = grid.count(core::CellState::Occupied);
  result.cells_unknown = grid.count(core::CellState::Unknown);

  // Reconstruction error against the simulator's truth.
  const double cap_m = 0.05;
  const core::Aabb region{tsdf.origin_W(),
                          tsdf.origin_W() + Eigen::Vector3d::Constant(config.tsdf.size_m)};
  const core::MeshDistance truth(world, region, cap_m);
  std::vector<double> errors;
  errors.reserve(points.points.size());
  for (const auto& p : points.points) errors.push_back(truth.distance(p.cast<double>()));
  if (!errors.empty()) {
    double sum = 0;
    for (double e : errors) sum += e;
    result.surface_error_mean_m = sum / double(errors.size());
    const auto k = static_cast<std::ptrdiff_t>(0.95 * double(errors.size() - 1));
    std::nth_element(errors.begin(), errors.begin() + k, errors.end());
    result.surface_error_p95_m = errors[static_cast<std::size_t>(k)];
  }
  scoreNavigation(grid, scene, result);

  io::writeJsonFile(write("summary.json"), summaryJson(result));
  io::writeJsonFile(write("config.json"), toJson(config));
  return result;
}

nlohmann::json summaryJson(const MappingDemoResult& r) {
  double render = 0, tsdf = 0, nav = 0;
  for (const auto& v : r.views) {
    render += v.render_ms;
    tsdf += v.tsdf_ms;
    nav += v.navigation_ms;
  }
  const double n = r.views.empty() ? 1.0 : double(r.views.size());
  return {{"scene_kind", sim::sceneKindName(r.scene.kind)},
          {"seed", r.scene.seed},
          {"target", r.scene.objects.at(static_cast<std::size_t>(r.scene.target_index)).model_id},
          {"views", r.views.size()},
          {"tsdf_observed_voxels", r.tsdf_observed_voxels},
          {"tsdf_voxels", r.tsdf_voxels},
          {"surface_vertices", r.surface_vertices},
          {"surface_triangles", r.surface_triangles},
          {"surface_points", r.surface_points},
          {"surface_error_mean_m", r.surface_error_mean_m},
          {"surface_error_p95_m", r.surface_error_p95_m},
          {"cells_free", r.cells_free},
          {"cells_occupied", r.cells_occupied},
          {"cells_unknown", r.cells_unknown},
          {"obstacle_recall", r.obstacle_recall},
          {"false_occupied_cells", r.false_occupied_cells},
          {"mean_render_ms", render / n},
          {"mean_tsdf_integrate_ms", tsdf / n},
          {"mean_navigation_update_ms", nav / n}};
}

std::string formatSummary(const MappingDemoResult& r, const std::filesystem::path& out_dir) {
  const nlohmann::json s = summaryJson(r);
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "scene        " << s["scene_kind"].get<std::string>() << ", seed " << r.scene.seed
    << ", " << r.scene.objects.size() << " objects, " << r.scene.obstacles.size()
    << " floor obstacle(s), target " << s["target"].get<std::string>() << "\n";
  o << "views        " << r.views.size() << " along the arc; mean render "
    << s["mean_render_ms"].get<double>() << " ms, TSDF integrate "
    << s["mean_tsdf_integrate_ms"].get<double>() << " ms, navigation update "
    << s["mean_navigation_update_ms"].get<double>() << " ms\n";
  o << "tsdf         " << r.tsdf_observed_voxels << " / " << r.tsdf_voxels << " voxels observed ("
    << 100.0 * double(r.tsdf_observed_voxels) / double(std::max<std::size_t>(1, r.tsdf_voxels))
    << " %); surface " << r.surface_triangles << " triangles, " << r.surface_points << " points\n";
  o << "surface err  mean " << 1000.0 * r.surface_error_mean_m << " mm, p95 "
    << 1000.0 * r.surface_error_p95_m << " mm to the true geometry\n";
  o << "navigation   free " << r.cells_free << ", occupied " << r.cells_occupied << ", unknown "
    << r.cells_unknown << " cells; obstacle recall " << 100.0 * r.obstacle_recall
    << " % of seen blocked cells, " << r.false_occupied_cells << " false occupied\n";
  o << "output       " << out_dir.string() << "/ (" << r.files.size() << " files: scene.json, "
    << "depth_NN.png (16-bit mm), depth_NN_preview.png, tsdf.npy + tsdf.json, vgn_grid.npz, "
    << "tsdf_mesh.ply, tsdf_points.ply, navmap.png, views.json, summary.json, config.json)\n";
  return o.str();
}

}  // namespace apm::app
