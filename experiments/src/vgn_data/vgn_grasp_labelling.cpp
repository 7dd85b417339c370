#include "apm/experiments/vgn_grasp_labelling.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "apm/core/mesh_distance.hpp"
#include "apm/sim/grasp_judge.hpp"

namespace apm::experiments {

int widestSuccessRunMiddle(const std::vector<std::uint8_t>& successes) {
  int best_start = -1, best_length = 0;
  for (int i = 0, n = static_cast<int>(successes.size()); i < n;) {
    if (!successes[static_cast<std::size_t>(i)]) { ++i; continue; }
    int j = i;
    while (j < n && successes[static_cast<std::size_t>(j)]) ++j;
    if (j - i > best_length) best_start = i, best_length = j - i;
    i = j;
  }
  return best_start < 0 ? -1 : best_start + (best_length - 1) / 2;
}

core::PointCloud cropVgnCloud(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                              const core::PointCloud& cloud_W) {
  const double s = config.workspace_size_m, m = config.crop_margin_m;
  const Eigen::Vector3d lo(m, m, config.plane_height_m + config.crop_above_plane_m);
  const Eigen::Vector3d hi(s - m, s - m, s);
  core::PointCloud out;
  for (std::size_t i = 0; i < cloud_W.points.size(); ++i) {
    const Eigen::Vector3d p = cloud_W.points[i].cast<double>() - ws.origin_W;
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    out.points.push_back(cloud_W.points[i]);
    if (cloud_W.hasNormals()) out.normals.push_back(cloud_W.normals[i]);
  }
  return out;
}

namespace {

// One trial of a stored grasp: the physical criterion on its target, the gripper fully open.
sim::GraspJudgeResult trial(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                            const VgnGraspSample& grasp, const sim::ObjectCatalog& catalog) {
  sim::Scene scene = ws.scene;
  scene.target_index = grasp.target_object;
  const Eigen::Isometry3d T_W_G = vgnGraspToWorld(grasp.pos_voxel, grasp.quat_wxyz, ws.origin_W,
                                                  config.gridVoxel_m(), config.gripper);
  return sim::judgeGrasp(scene, T_W_G, config.gripper.max_opening_m, config.gripper,
                         config.judge, catalog);
}

}  // namespace

bool judgeVgnGrasp(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                   const VgnGraspSample& grasp, const sim::ObjectCatalog& catalog) {
  return trial(config, ws, grasp, catalog).judgement == sim::GraspJudgement::Success;
}

namespace {

// The object whose surface lies nearest a point (the first on ties).
class NearestObject {
 public:
  NearestObject(const VgnWorkspaceScene& ws, double workspace_size_m,
                const sim::ObjectCatalog& catalog) {
    const core::Aabb region{ws.origin_W,
                            ws.origin_W + Eigen::Vector3d::Constant(workspace_size_m)};
    for (const core::TriangleMesh& mesh : sim::objectWorldMeshes(ws.scene, catalog))
      distances_.push_back(std::make_unique<core::MeshDistance>(mesh, region, kMaxDistance_m));
  }
  [[nodiscard]] int of(const Eigen::Vector3d& p_W) const {
    int best = 0;
    double best_d = kMaxDistance_m + 1.0;
    for (std::size_t i = 0; i < distances_.size(); ++i) {
      const double d = distances_[i]->distance(p_W);
      if (d < best_d) best = static_cast<int>(i), best_d = d;
    }
    return best;
  }

 private:
  static constexpr double kMaxDistance_m = 0.1;
  std::vector<std::unique_ptr<core::MeshDistance>> distances_;
};

}  // namespace

int nearestVgnObject(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                     const Eigen::Vector3d& p_W, const sim::ObjectCatalog& catalog) {
  return NearestObject(ws, config.workspace_size_m, catalog).of(p_W);
}

namespace {

// VGN's initial grasp frame: z = -n, x = world x (or y) made orthogonal to z.
Eigen::Matrix3d frameOfNormal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d z = -n;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  if (std::abs(std::abs(x.dot(z)) - 1.0) <= 1e-4) x = Eigen::Vector3d::UnitY();  // np.isclose
  const Eigen::Vector3d y = z.cross(x).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

// Candidate as stored (float32), so the judged pose is the stored one bit for bit.
VgnGraspSample candidate(const Eigen::Vector3d& origin_vgn_W, const Eigen::Matrix3d& R,
                         const VgnWorkspaceScene& ws, double voxel_m, int target) {
  VgnGraspSample g;
  g.pos_voxel = ((origin_vgn_W - ws.origin_W) / voxel_m).cast<float>();
  const Eigen::Quaterniond q(R);
  g.quat_wxyz = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()).cast<float>();
  g.target_object = target;
  return g;
}

VgnGraspSample labelPoint(const VgnDataConfig& config, const VgnWorkspaceScene& ws,
                          const Eigen::Vector3d& origin_vgn_W, const Eigen::Vector3d& normal,
                          int target, const sim::ObjectCatalog& catalog) {
  const Eigen::Matrix3d R0 = frameOfNormal(normal);
  const int n = config.yaws_per_point;
  std::vector<VgnGraspSample> tried;
  std::vector<float> widths;
  std::vector<std::uint8_t> successes;
  for (int k = 0; k < n; ++k) {
    const double yaw = n == 1 ? 0.0 : std::numbers::pi * k / (n - 1);
    const Eigen::Matrix3d R = R0 * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    VgnGraspSample g = candidate(origin_vgn_W, R, ws, config.gridVoxel_m(), target);
    const sim::GraspJudgeResult r = trial(config, ws, g, catalog);
    const bool ok = r.judgement == sim::GraspJudgement::Success;
    successes.push_back(ok ? 1 : 0);
    widths.push_back(static_cast<float>(ok ? r.final_opening_m : config.gripper.max_opening_m));
    tried.push_back(std::move(g));
  }
  const int best = widestSuccessRunMiddle(successes);
  const auto keep = static_cast<std::size_t>(best < 0 ? n - 1 : best);
  VgnGraspSample out = tried[keep];
  out.width_m = widths[keep];
  out.label = best >= 0;
  out.yaw_success = successes;
  return out;
}

// A drawn surface point, its normal and the offset of the VGN frame along it.
struct Draw {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
  double depth_m = 0.0;
  [[nodiscard]] Eigen::Vector3d origin_vgn_W() const { return point + depth_m * normal; }
};

}  // namespace

std::vector<VgnGraspSample> sampleVgnGrasps(const VgnDataConfig& config,
                                            const VgnWorkspaceScene& ws,
                                            const core::PointCloud& cropped_W, core::Rng& rng,
                                            const sim::ObjectCatalog& catalog) {
  if (cropped_W.empty() || ws.scene.objects.empty()) return {};
  if (!cropped_W.hasNormals())
    throw std::invalid_argument("sampleVgnGrasps: the cloud needs normals");
  const NearestObject nearest(ws, config.workspace_size_m, catalog);
  const auto last = static_cast<std::int64_t>(cropped_W.points.size()) - 1;
  const double d = config.gripper.finger_depth_m, eps = config.depth_eps;
  const double lo = config.crop_margin_m, hi = config.workspace_size_m - config.crop_margin_m;
  std::vector<VgnGraspSample> out;
  for (int g = 0; g < config.grasps_per_scene; ++g) {
    std::optional<Draw> pick;
    for (int n = 0; n < config.max_point_draws && !pick; ++n) {
      const auto i = static_cast<std::size_t>(rng.uniformInt(0, last));
      if (!(cropped_W.normals[i].z() > config.min_normal_z)) continue;
      const Eigen::Vector3d normal = cropped_W.normals[i].cast<double>().normalized();
      Draw draw{cropped_W.points[i].cast<double>(), normal, rng.uniform(-eps * d, (1.0 + eps) * d)};
      const Eigen::Vector3d p = draw.origin_vgn_W() - ws.origin_W;
      if ((p.array() >= lo).all() && (p.array() <= hi).all()) pick = draw;
    }
    if (!pick) break;
    out.push_back(labelPoint(config, ws, pick->origin_vgn_W(), pick->normal,
                             nearest.of(pick->point), catalog));
  }
  return out;
}

}  // namespace apm::experiments
