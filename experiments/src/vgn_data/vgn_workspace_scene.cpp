#include "apm/experiments/vgn_workspace_scene.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "apm/sim/scene_collision.hpp"
#include "vgn_random.hpp"

namespace apm::experiments {
namespace {

std::vector<std::string> modelIds(const VgnDataConfig& config, const sim::ObjectCatalog& catalog) {
  if (!config.object_ids.empty()) {
    for (const auto& id : config.object_ids) (void)catalog.at(id);  // throws naming the id
    return config.object_ids;
  }
  std::vector<std::string> ids;
  for (const auto& model : catalog.models()) ids.push_back(model.id);
  if (ids.empty()) throw std::invalid_argument("object_ids: the catalogue is empty");
  return ids;
}

const std::string& pick(const std::vector<std::string>& ids, core::Rng& rng) {
  const auto last = static_cast<std::int64_t>(ids.size()) - 1;
  return ids[static_cast<std::size_t>(rng.uniformInt(0, last))];
}

double topZ(const VgnDataConfig& config) { return config.table_height_m; }

// The object at orientation q with its bounds' centre at (x, y) (world) and its bounds' bottom
// at bottom_z.
sim::SceneObject placed(const std::string& id, const Eigen::Quaterniond& q, double x, double y,
                        double bottom_z, const sim::ObjectCatalog& catalog) {
  sim::SceneObject o;
  o.model_id = id;
  o.pose.orientation = q;
  const core::Aabb box = sim::modelAabb(catalog.at(id), o.pose.T_W_O());
  o.pose.position_m = Eigen::Vector3d(x - box.center().x(), y - box.center().y(),
                                      bottom_z - box.min_m.z());
  return o;
}

// Four walls around the workspace less bin_margin_m per side, standing on the top.
std::vector<sim::OrientedBox> binWalls(const VgnDataConfig& c, const Eigen::Vector3d& origin_W) {
  const double lo = c.bin_margin_m, hi = c.workspace_size_m - c.bin_margin_m;
  const double t = c.bin_wall_thickness_m, h = c.bin_wall_height_m;
  const double mid = 0.5 * c.workspace_size_m, len = hi - lo + 2.0 * t;
  const double z = topZ(c) + 0.5 * h;
  std::vector<sim::OrientedBox> walls(4);
  const Eigen::Vector2d xy[4] = {{lo - 0.5 * t, mid}, {hi + 0.5 * t, mid},
                                 {mid, lo - 0.5 * t}, {mid, hi + 0.5 * t}};
  for (int i = 0; i < 4; ++i) {
    walls[i].T_W_B = Eigen::Translation3d(origin_W.x() + xy[i].x(), origin_W.y() + xy[i].y(), z) *
                     Eigen::Isometry3d::Identity();
    walls[i].size_m = i < 2 ? Eigen::Vector3d(t, len, h) : Eigen::Vector3d(len, t, h);
  }
  return walls;
}

bool insideWorkspace(const Eigen::Vector3d& p_W, const VgnWorkspaceScene& ws, double size_m) {
  const Eigen::Vector3d p = p_W - ws.origin_W;
  return (p.array() >= 0.0).all() && (p.array() <= size_m).all();
}

// VGN's remove_and_wait: settle, remove what left the cube, until nothing leaves.
void settleAndPrune(VgnWorkspaceScene& ws, const VgnDataConfig& config,
                    const sim::ObjectCatalog& catalog) {
  for (int round = 0; round < config.max_settle_rounds && !ws.scene.objects.empty(); ++round) {
    const sim::SettleResult settled = sim::settleObjects(ws.scene, {}, config.settle, catalog);
    ws.rested = ws.rested && settled.rested;
    ws.scene = settled.scene;
    const auto outside = [&](const sim::SceneObject& o) {
      return !insideWorkspace(o.pose.position_m, ws, config.workspace_size_m);
    };
    const auto gone = std::remove_if(ws.scene.objects.begin(), ws.scene.objects.end(), outside);
    if (gone == ws.scene.objects.end()) return;
    ws.scene.objects.erase(gone, ws.scene.objects.end());
  }
}

double highestTop(const sim::Scene& scene, double floor_z, const sim::ObjectCatalog& catalog) {
  double z = floor_z;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    z = std::max(z, sim::objectWorldAabb(scene, i, catalog).max_m.z());
  return z;
}

void dropPile(VgnWorkspaceScene& ws, const VgnDataConfig& c, int count,
              const std::vector<std::string>& ids, core::Rng& rng,
              const sim::ObjectCatalog& catalog) {
  const std::vector<sim::OrientedBox> walls = binWalls(c, ws.origin_W);
  sim::SettleConfig drop_settle = c.settle;
  drop_settle.timeout_s = c.drop_settle_s;
  const double s = c.workspace_size_m;
  for (int n = 0; n < count; ++n) {
    const std::string& id = pick(ids, rng);
    const Eigen::Quaterniond q = vgn::uniformRotation(rng);
    const double x = ws.origin_W.x() + rng.uniform(s / 3.0, 2.0 * s / 3.0);
    const double y = ws.origin_W.y() + rng.uniform(s / 3.0, 2.0 * s / 3.0);
    sim::SceneObject o = placed(id, q, x, y, 0.0, catalog);
    const core::Aabb box = sim::modelAabb(catalog.at(id), o.pose.T_W_O());
    // Centre drop_height_m above the top, but never into what already lies there.
    const double bottom = std::max(topZ(c) + c.drop_height_m - 0.5 * box.size().z(),
                                   highestTop(ws.scene, topZ(c), catalog) + c.drop_clearance_m);
    ws.scene.objects.push_back(placed(id, q, x, y, bottom, catalog));
    const sim::SettleResult settled = sim::settleObjects(ws.scene, walls, drop_settle, catalog);
    ws.scene = settled.scene;
  }
}

void placePacked(VgnWorkspaceScene& ws, const VgnDataConfig& c, int count,
                 const std::vector<std::string>& ids, core::Rng& rng,
                 const sim::ObjectCatalog& catalog) {
  for (int attempt = 0; attempt < c.packed_max_attempts &&
                        static_cast<int>(ws.scene.objects.size()) < count;
       ++attempt) {
    const std::string& id = pick(ids, rng);
    const double x = rng.uniform(c.packed_xy_min_m, c.packed_xy_max_m);
    const double y = rng.uniform(c.packed_xy_min_m, c.packed_xy_max_m);
    const double yaw = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    sim::SceneObject o = placed(id, q, 0.0, 0.0, topZ(c) + c.packed_gap_m, catalog);
    o.pose.position_m.x() = ws.origin_W.x() + x;  // the frame origin, as VGN places its base
    o.pose.position_m.y() = ws.origin_W.y() + y;
    ws.scene.objects.push_back(o);
    if (!sim::findCollisions(ws.scene, catalog).empty()) ws.scene.objects.pop_back();
  }
}

}  // namespace

VgnWorkspaceScene emptyVgnWorkspace(const VgnDataConfig& config) {
  VgnWorkspaceScene ws;
  ws.scene.table.center_xy_m = Eigen::Vector2d::Zero();
  ws.scene.table.top_size_m = Eigen::Vector2d::Constant(config.table_top_side_m);
  ws.scene.table.height_m = config.table_height_m;
  const double half = 0.5 * config.workspace_size_m;
  ws.origin_W = Eigen::Vector3d(-half, -half, config.table_height_m - config.plane_height_m);
  ws.scene.target_rough_box = {ws.origin_W, ws.origin_W + Eigen::Vector3d::Constant(2.0 * half)};
  return ws;
}

VgnWorkspaceScene makeVgnWorkspaceScene(const VgnDataConfig& config, VgnSceneKind kind,
                                        core::Rng& rng, const sim::ObjectCatalog& catalog) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnDataConfig: " + e);
  const std::vector<std::string> ids = modelIds(config, catalog);
  VgnWorkspaceScene ws = emptyVgnWorkspace(config);
  const int count = vgn::poisson(rng, config.object_count_lambda) + 1;
  ws.objects_drawn = count;
  if (kind == VgnSceneKind::Pile) dropPile(ws, config, count, ids, rng, catalog);
  else placePacked(ws, config, count, ids, rng, catalog);
  settleAndPrune(ws, config, catalog);
  return ws;
}

}  // namespace apm::experiments
