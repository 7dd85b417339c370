// The five pictures of a step. The overview, ig and paths views share one virtual camera (high
// above the table on the robot's side, the rough target in the middle), so a person stepping
// through them sees the same frame; tsdf looks at the target cube from the step's camera side;
// depth is the head camera's own image.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "apm/core/look_at.hpp"
#include "apm/sim/mesh_primitives.hpp"
#include "sim_step_renderer_views.hpp"

namespace apm::app::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Lines and points keep their look at any size: pixel sizes grow with the image.
float sizeScale(int w, int h) { return std::max(0.5f, std::min(static_cast<float>(w) / 640.0f, static_cast<float>(h) / 480.0f)); }

// A pinhole with a vertical field of view fov_rad on the image's shorter side.
core::CameraConfig pictureCamera(int w, int h, double short_side_fov_rad, double near_m, double far_m) {
  core::CameraConfig c;
  c.intrinsics = sim::intrinsicsForFov(w, h, 1.0);
  c.intrinsics.fx_px = c.intrinsics.fy_px = 0.5 * std::min(w, h) / std::tan(0.5 * short_side_fov_rad);
  c.near_m = near_m;
  c.far_m = far_m;
  return c;
}

Eigen::Vector3d onFloor(const Eigen::Vector2d& p, double z_m) { return {p.x(), p.y(), z_m}; }

// Metre grid lines on the floor around the robot's start, for scale.
sim::LineBatch floorGrid(const sim::Scene& s) {
  sim::LineBatch g;
  g.width_px = 1.0f;
  const Eigen::Vector3f grey(0.74f, 0.74f, 0.71f);
  const double x0 = std::round(s.robot_start.x_m);
  const double y0 = std::round(s.robot_start.y_m);
  for (int i = -5; i <= 5; ++i) {
    g.add({x0 + i, y0 - 5.0, 0.002}, {x0 + i, y0 + 5.0, 0.002}, grey);
    g.add({x0 - 5.0, y0 + i, 0.002}, {x0 + 5.0, y0 + i, 0.002}, grey);
  }
  return g;
}

// The robot at a base pose with its head camera at T_W_C: base, mast, head and a view frustum.
void addRobot(const core::Pose2& base, const Eigen::Isometry3d& T_W_C, float scale, sim::DrawList& d) {
  auto tris = std::make_shared<sim::ShadedTriangles>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(base.x_m, base.y_m, 0.15);
  T.linear() = Eigen::AngleAxisd(base.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sim::shadeMesh(sim::makeCylinderMesh(0.27, 0.30, 32).transformed(T), {0.28f, 0.30f, 0.36f}, *tris);
  const double mast_top = std::max(0.4, T_W_C.translation().z() - 0.12);
  // The mast stands between the base's centre and the head camera (which sits ahead of it).
  Eigen::Isometry3d M = T;
  const Eigen::Vector2d mast_xy = 0.5 * (base.position() + T_W_C.translation().head<2>());
  M.translation() = Eigen::Vector3d(mast_xy.x(), mast_xy.y(), 0.3 + 0.5 * (mast_top - 0.3));
  sim::shadeMesh(sim::makeBoxMesh({0.22, 0.26, mast_top - 0.3}).transformed(M), {0.82f, 0.82f, 0.85f}, *tris);
  sim::shadeMesh(sim::makeBoxMesh({0.10, 0.16, 0.10}).transformed(T_W_C), {0.20f, 0.20f, 0.22f}, *tris);
  d.triangles.push_back(std::move(tris));
  sim::LineBatch f;
  f.width_px = 2.0f * scale;
  const Eigen::Vector3f orange(1.0f, 0.55f, 0.05f);
  const double r = 0.35;  // frustum length
  const Eigen::Vector3d o = T_W_C.translation();
  const Eigen::Vector3d corners[4] = {T_W_C * Eigen::Vector3d(-0.7 * r, -0.52 * r, r), T_W_C * Eigen::Vector3d(0.7 * r, -0.52 * r, r),
                                      T_W_C * Eigen::Vector3d(0.7 * r, 0.52 * r, r), T_W_C * Eigen::Vector3d(-0.7 * r, 0.52 * r, r)};
  for (int i = 0; i < 4; ++i) {
    f.add(o, corners[i], orange);
    f.add(corners[i], corners[(i + 1) % 4], orange);
  }
  d.lines.push_back(std::move(f));
}

// The base positions of steps 0..step as a line on the floor with a dot per step.
void addDrivenPath(const std::vector<Step>& steps, std::size_t step, float scale, sim::DrawList& d) {
  sim::LineBatch line;
  line.width_px = 3.0f * scale;
  sim::PointBatch dots;
  dots.size_px = 7.0f * scale;
  const Eigen::Vector3f dark(0.10f, 0.10f, 0.12f);
  for (std::size_t k = 0; k <= step && k < steps.size(); ++k) {
    const Eigen::Vector3d p = onFloor(steps[k].base_W.position(), 0.015);
    dots.add(p, k == step ? Eigen::Vector3f(1.0f, 0.55f, 0.05f) : dark);
    if (k > 0) line.add(onFloor(steps[k - 1].base_W.position(), 0.015), p, dark);
  }
  d.lines.push_back(std::move(line));
  d.points.push_back(std::move(dots));
}

sim::DrawList sceneDrawList(const EpisodeModel& e) {
  sim::DrawList d;
  d.triangles.push_back(e.world);
  d.lines.push_back(floorGrid(e.scene));
  return d;
}

// Where t lies in [lo, hi] (1 when the range is empty).
double normalised(double t, double lo, double hi) { return hi > lo ? std::clamp((t - lo) / (hi - lo), 0.0, 1.0) : 1.0; }

// Diverging: -1 blue, 0 near white, +1 red.
Eigen::Vector3f tsdfColor(float v) {
  const Eigen::Vector3f mid(0.95f, 0.93f, 0.85f);
  const Eigen::Vector3f neg(0.12f, 0.30f, 0.85f);
  const Eigen::Vector3f pos(0.85f, 0.18f, 0.12f);
  const float a = std::clamp(std::abs(v), 0.0f, 1.0f);
  return v < 0.0f ? ((1.0f - a) * mid + a * neg) : ((1.0f - a) * mid + a * pos);
}

// Cubes for the observed voxels at and behind the surface: tsdf <= kShownTsdfMax (about a voxel
// in front of it with the reference's 4-voxel truncation). Free space in front would hide it.
constexpr float kShownTsdfMax = 0.3f;

std::shared_ptr<sim::ShadedTriangles> voxelCubes(const core::TsdfVolume& tsdf) {
  const double vox = tsdf.voxelSize_m();
  const core::TriangleMesh cube = sim::makeBoxMesh(Eigen::Vector3d::Constant(0.8 * vox));
  // Each face keeps its shading from voxel to voxel: shade a white cube once, tint per voxel.
  sim::ShadedTriangles white;
  sim::shadeMesh(cube, {1.0f, 1.0f, 1.0f}, white);
  auto out = std::make_shared<sim::ShadedTriangles>();
  const int n = tsdf.resolution();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (!tsdf.observed(i, j, k)) continue;
        const float v = tsdf.tsdf(i, j, k);
        if (!(v <= kShownTsdfMax)) continue;
        const Eigen::Vector3f c = tsdf.voxelCentre_W(i, j, k).cast<float>();
        const Eigen::Vector3f color = tsdfColor(v);
        for (const Eigen::Vector3f& p : white.vertices_W) out->vertices_W.push_back(p + c);
        for (const Eigen::Vector3f& lit : white.rgb) out->rgb.push_back(lit.cwiseProduct(color));
      }
  return out;
}

sim::LineBatch cubeEdges(const Eigen::Vector3d& lo, double size_m, float width_px) {
  sim::LineBatch b;
  b.width_px = width_px;
  const Eigen::Vector3f grey(0.35f, 0.35f, 0.38f);
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector3d a = lo;
      a[(axis + 1) % 3] += (c & 1) ? size_m : 0.0;
      a[(axis + 2) % 3] += (c & 2) ? size_m : 0.0;
      Eigen::Vector3d z = a;
      z[axis] += size_m;
      b.add(a, z, grey);
    }
  return b;
}

}  // namespace

Eigen::Vector3f sequentialColor(double t) {
  static const Eigen::Vector3f stops[5] = {{0.27f, 0.00f, 0.33f}, {0.23f, 0.32f, 0.55f}, {0.13f, 0.57f, 0.55f},
                                           {0.37f, 0.79f, 0.38f}, {0.99f, 0.91f, 0.14f}};
  const double x = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const auto f = static_cast<float>(x - i);
  return (1.0f - f) * stops[i] + f * stops[i + 1];
}

core::CameraConfig overviewCamera(int width_px, int height_px) {
  return pictureCamera(width_px, height_px, 50.0 * kPi / 180.0, 0.05, 30.0);
}

Eigen::Isometry3d overviewPose(const EpisodeModel& e) {
  const Eigen::Vector3d t = e.rough_W.center();
  Eigen::Vector2d away = e.scene.robot_start.position() - t.head<2>();
  if (away.norm() < 1e-6) away = Eigen::Vector2d::UnitX();
  away.normalize();
  // Centred between the target and the robot's start, seen from the side of the line between
  // them (so the robot does not hide the table) and from high up.
  const Eigen::Vector2d c = t.head<2>() + 0.7 * away;
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-60.0 * kPi / 180.0) * away;
  return core::lookAtCameraPose({c.x() + 2.4 * d.x(), c.y() + 2.4 * d.y(), 3.4}, {c.x(), c.y(), 0.3});
}

sim::RgbImage drawOverview(Renderers& r, const EpisodeModel& e, const std::vector<Step>& steps,
                           std::size_t step, int w, int h) {
  const float scale = sizeScale(w, h);
  sim::DrawList d = sceneDrawList(e);
  addRobot(steps[step].base_W, steps[step].T_W_C, scale, d);
  addDrivenPath(steps, step, scale, d);
  return r.color.render(overviewCamera(w, h), overviewPose(e), d);
}

sim::RgbImage drawTsdf(Renderers& r, const EpisodeModel& e, const core::TsdfVolume& tsdf,
                       const Step& step, int w, int h) {
  const double size = tsdf.config().size_m;
  const Eigen::Vector3d c = tsdf.origin_W() + Eigen::Vector3d::Constant(0.5 * size);
  // From the side the head camera looked from, raised so the cube's top shows.
  Eigen::Vector3d dir = step.T_W_C.translation() - c;
  dir.z() = 0.0;
  if (dir.norm() < 1e-6) dir = Eigen::Vector3d::UnitX();
  dir = dir.normalized() + Eigen::Vector3d(0.0, 0.0, 0.8);
  const Eigen::Isometry3d T_W_C = core::lookAtCameraPose(c + 3.3 * size * dir.normalized(), c);
  sim::DrawList d;
  d.triangles.push_back(e.table_only);
  d.triangles.push_back(voxelCubes(tsdf));
  d.lines.push_back(cubeEdges(tsdf.origin_W(), size, 1.5f * sizeScale(w, h)));
  return r.color.render(pictureCamera(w, h, 45.0 * kPi / 180.0, 0.02, 10.0), T_W_C, d);
}

sim::RgbImage drawIg(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h) {
  const float scale = sizeScale(w, h);
  sim::DrawList d = sceneDrawList(e);
  addRobot(step.base_W, step.T_W_C, scale, d);
  double max_ig = 0.0;
  for (const StepPath& p : step.paths)
    for (const double ig : p.view_ig) max_ig = std::max(max_ig, ig);
  sim::LineBatch paths;
  paths.width_px = 1.5f * scale;
  sim::LineBatch rays;  // each view's optical axis, 0.15 m
  rays.width_px = 2.0f * scale;
  sim::PointBatch views;
  views.size_px = 9.0f * scale;
  views.on_top = true;
  for (const StepPath& p : step.paths) {
    for (std::size_t i = 1; i < p.points_W.size(); ++i)
      paths.add(onFloor(p.points_W[i - 1], 0.02), onFloor(p.points_W[i], 0.02), {0.55f, 0.55f, 0.58f});
    for (std::size_t i = 0; i < p.view_poses_W.size(); ++i) {
      const Eigen::Vector3f color = sequentialColor(normalised(p.view_ig[i], 0.0, max_ig));
      const Eigen::Isometry3d& T = p.view_poses_W[i];
      views.add(T.translation(), color);
      rays.add(T.translation(), T * Eigen::Vector3d(0.0, 0.0, 0.15), color);
    }
  }
  d.lines.push_back(std::move(paths));
  d.lines.push_back(std::move(rays));
  d.points.push_back(std::move(views));
  return r.color.render(overviewCamera(w, h), overviewPose(e), d);
}

sim::RgbImage drawPaths(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h) {
  const float scale = sizeScale(w, h);
  sim::DrawList d = sceneDrawList(e);
  addRobot(step.base_W, step.T_W_C, scale, d);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const StepPath& p : step.paths) {
    lo = std::min(lo, p.utility);
    hi = std::max(hi, p.utility);
  }
  sim::LineBatch candidates;
  candidates.width_px = 3.0f * scale;
  sim::LineBatch chosen;
  chosen.width_px = 7.0f * scale;
  chosen.on_top = true;
  for (std::size_t k = 0; k < step.paths.size(); ++k) {
    const StepPath& p = step.paths[k];
    const bool is_chosen = static_cast<int>(k) == step.chosen_path;
    const Eigen::Vector3f color = is_chosen ? Eigen::Vector3f(0.95f, 0.15f, 0.80f)
                                            : sequentialColor(normalised(p.utility, lo, hi));
    for (std::size_t i = 1; i < p.points_W.size(); ++i)
      (is_chosen ? chosen : candidates).add(onFloor(p.points_W[i - 1], 0.02), onFloor(p.points_W[i], 0.02), color);
  }
  // Stable grasps: a dot at the grasp centre and the approach (+z of G) leading into it.
  sim::LineBatch approach;
  approach.width_px = 2.0f * scale;
  approach.on_top = true;
  sim::PointBatch centres;
  centres.size_px = 7.0f * scale;
  centres.on_top = true;
  const Eigen::Vector3f green(0.10f, 0.85f, 0.25f);
  for (const StepGrasp& g : step.grasps) {
    if (!g.stable) continue;
    approach.add(g.T_W_G * Eigen::Vector3d(0.0, 0.0, -0.08), g.T_W_G.translation(), green);
    centres.add(g.T_W_G.translation(), green);
  }
  d.lines.push_back(std::move(candidates));
  d.lines.push_back(std::move(chosen));
  d.lines.push_back(std::move(approach));
  d.points.push_back(std::move(centres));
  return r.color.render(overviewCamera(w, h), overviewPose(e), d);
}

sim::RgbImage drawDepth(Renderers& r, const EpisodeModel& e, const Step& step, int w, int h) {
  const core::DepthImage depth = r.depthFor(e).render(step.T_W_C);
  float lo = std::numeric_limits<float>::infinity();
  float hi = 0.0f;
  for (const float z : depth.depth_m)
    if (z > 0.0f) {
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  // The camera's own pixels, scaled to the asked size (nearest); near bright, far dark, no
  // return black. The colour map is tabulated once (256 levels).
  static const std::vector<std::array<std::uint8_t, 3>> lut = [] {
    std::vector<std::array<std::uint8_t, 3>> t(256);
    for (int i = 0; i < 256; ++i) {
      const Eigen::Vector3f c = sequentialColor(i / 255.0) * 255.0f;
      for (int ch = 0; ch < 3; ++ch) t[std::size_t(i)][std::size_t(ch)] = static_cast<std::uint8_t>(std::lround(std::clamp(c[ch], 0.0f, 255.0f)));
    }
    return t;
  }();
  const float range = hi > lo ? hi - lo : 1.0f;
  sim::RgbImage out{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3u, 0u)};
  for (int v = 0; v < h; ++v) {
    const int sv = std::min(depth.height_px - 1, (2 * v + 1) * depth.height_px / (2 * h));
    std::uint8_t* row = out.rgb.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(w) * 3u;
    for (int u = 0; u < w; ++u) {
      const int su = std::min(depth.width_px - 1, (2 * u + 1) * depth.width_px / (2 * w));
      const float z = depth.at(su, sv);
      if (!(z > 0.0f)) continue;
      const auto level = static_cast<std::size_t>(std::clamp(255.0f * (1.0f - (z - lo) / range) + 0.5f, 0.0f, 255.0f));
      std::copy(lut[level].begin(), lut[level].end(), row + 3 * u);
    }
  }
  return out;
}

}  // namespace apm::app::render
