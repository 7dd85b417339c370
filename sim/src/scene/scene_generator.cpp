#include "apm/sim/scene_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "apm/core/random.hpp"
#include "collision_internal.hpp"

namespace apm::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// A rectangle in the floor plane.
struct Rect {
  Eigen::Vector2d c;
  double yaw;
  Eigen::Vector2d half;
  [[nodiscard]] Eigen::Matrix2d R() const { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }
  [[nodiscard]] std::array<Eigen::Vector2d, 4> corners() const {
    const Eigen::Matrix2d r = R();
    return {c + r * Eigen::Vector2d(half.x(), half.y()), c + r * Eigen::Vector2d(-half.x(), half.y()),
            c + r * Eigen::Vector2d(-half.x(), -half.y()), c + r * Eigen::Vector2d(half.x(), -half.y())};
  }
};

double pointRectDistance(const Eigen::Vector2d& p, const Rect& r) {
  const Eigen::Vector2d q = r.R().transpose() * (p - r.c);
  return (q.cwiseAbs() - r.half).cwiseMax(0.0).norm();
}

bool rectsOverlap(const Rect& a, const Rect& b) {  // separating axis test
  const auto ca = a.corners(), cb = b.corners();
  for (const Rect* r : {&a, &b})
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = r->R().col(k);
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& p : ca) { amin = std::min(amin, axis.dot(p)); amax = std::max(amax, axis.dot(p)); }
      for (const auto& p : cb) { bmin = std::min(bmin, axis.dot(p)); bmax = std::max(bmax, axis.dot(p)); }
      if (amax < bmin || bmax < amin) return false;
    }
  return true;
}

double rectRectDistance(const Rect& a, const Rect& b) {
  if (rectsOverlap(a, b)) return 0.0;
  double d = INFINITY;
  for (const auto& p : a.corners()) d = std::min(d, pointRectDistance(p, b));
  for (const auto& p : b.corners()) d = std::min(d, pointRectDistance(p, a));
  return d;
}

// Does the xy segment a-b cross the footprint of a box or vertical cylinder part?
bool segmentHitsPartXY(const ShapePart& part, const Eigen::Isometry3d& T_W_P,
                       const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector3d z = T_W_P.linear().col(2);
  if (part.kind == PartKind::Box) {
    // Slab test in the part frame at the part's centre height.
    const double h = T_W_P.translation().z();
    const Eigen::Vector3d pa = T_W_P.inverse() * Eigen::Vector3d(a.x(), a.y(), h);
    const Eigen::Vector3d pb = T_W_P.inverse() * Eigen::Vector3d(b.x(), b.y(), h);
    const Eigen::Vector3d d = pb - pa;
    const Eigen::Vector3d half = 0.5 * part.box_size_m;
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        if (std::abs(pa[k]) > half[k]) return false;
        continue;
      }
      double ta = (-half[k] - pa[k]) / d[k], tb = (half[k] - pa[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }
  if ((part.kind == PartKind::Cylinder || part.kind == PartKind::Tube) && std::abs(z.z()) > 0.999) {
    const Eigen::Vector2d c = T_W_P.translation().head<2>();
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((c - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - c).norm() <= part.radius_m;
  }
  return false;
}

bool segmentHitsObjectXY(const ObjectModel& m, const Eigen::Isometry3d& T_W_O,
                         const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  for (const auto& p : m.parts)
    if (segmentHitsPartXY(p, T_W_O * p.T_O_P, a, b)) return true;
  return false;
}

struct Placed {
  const ObjectModel* model = nullptr;
  ObjectPose pose;
  core::Aabb aabb;        // world
  core::Aabb aabb_T;      // in the table frame
  detail::Collider collider;  // only for ObjectSpacing::NoCollision
};

// The target rule's candidates: allowed by the catalogue and not among the last
// target_excluded_last_n of the list.
std::vector<bool> targetCandidates(const SceneGenConfig& cfg, const std::vector<const ObjectModel*>& models) {
  const std::size_t n = models.size();
  const std::size_t excluded = std::min(n, static_cast<std::size_t>(cfg.target_excluded_last_n));
  std::vector<bool> out(n, false);
  for (std::size_t i = 0; i + excluded < n; ++i) out[i] = models[i]->may_be_target;
  return out;
}

// complex_occluded targets: candidates with a strictly taller object (upright) in the set.
std::vector<std::size_t> hardTargetCandidates(const std::vector<const ObjectModel*>& models,
                                              const std::vector<bool>& candidate) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (!candidate[i]) continue;
    for (std::size_t j = 0; j < models.size(); ++j)
      if (j != i && models[j]->nominal_size_m.z() > models[i]->nominal_size_m.z()) {
        out.push_back(i);
        break;
      }
  }
  return out;
}

class Generator {
 public:
  Generator(const SceneGenConfig& cfg, const ObjectCatalog& catalog)
      : cfg_(cfg), catalog_(catalog), rng_(cfg.seed), cache_(true) {}

  Scene run();

 private:
  void sampleTable();
  void sampleObstacle();
  // One full placement attempt; on failure returns the id of the object that could not be placed.
  std::optional<std::string> placeObjects();
  // complex_occluded: the target near the far edge, then its occluder; false if either failed.
  bool placeHardTarget(std::size_t ti);
  bool placeOccluder(std::size_t ti);
  // Any remaining object anywhere in the square (hard scenes: nearer than the target if it matters).
  bool placeFree(std::size_t i);
  void chooseTarget();
  void setRoughTargetBox();
  // A pose for m with its bounds centre at table-frame xy; nullopt if it leaves the top or does
  // not stand apart from the objects already placed.
  std::optional<Placed> tryPose(const ObjectModel& m, const Eigen::Quaterniond& rest, double yaw,
                                const Eigen::Vector2d& c_T);
  [[nodiscard]] bool standsApart(const Placed& p) const;
  Eigen::Quaterniond drawRest(const ObjectModel& m);
  [[nodiscard]] double distXY(const core::Aabb& b) const {
    return (b.center().head<2>() - scene_.robot_start.position()).norm();
  }
  [[nodiscard]] Eigen::Vector2d tableToWorldXY(const Eigen::Vector2d& p_T) const {
    return (scene_.table.T_W_T() * Eigen::Vector3d(p_T.x(), p_T.y(), 0.0)).head<2>();
  }

  const SceneGenConfig& cfg_;
  const ObjectCatalog& catalog_;
  core::Rng rng_;
  detail::CollisionCache cache_;
  Scene scene_;
  double square_m_ = 0.0;
  std::vector<const ObjectModel*> models_;  // config id order
  std::vector<bool> candidate_;             // per model: may it be the target
  std::vector<detail::Collider> table_colliders_;
  std::vector<Placed> placed_;  // in config id order once complete
  int target_ = -1;
  double target_dist_ = INFINITY;    // hard scenes: the preset target's distance and height
  double target_height_ = INFINITY;
};

void Generator::sampleTable() {
  const double bearing = rng_.uniform(-kPi, kPi);
  scene_.robot_start = core::Pose2{0.0, 0.0, bearing};
  Table& t = scene_.table;
  t.center_xy_m = cfg_.table_distance_m * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  t.yaw_rad = bearing;
  t.top_size_m = cfg_.table_top_size_m;
  t.height_m = rng_.uniform(cfg_.table_height_min_m, cfg_.table_height_max_m);
  t.thickness_m = cfg_.table_thickness_m;
  t.leg_size_m = cfg_.table_leg_size_m;
  for (const auto& b : t.boxes()) table_colliders_.push_back(detail::makeBoxCollider(b));
}

void Generator::sampleObstacle() {
  const Table& t = scene_.table;
  const Rect table_rect{t.center_xy_m, t.yaw_rad, 0.5 * t.top_size_m};
  const double robot_clear = cfg_.robot_footprint_radius_m + cfg_.obstacle_robot_clearance_m;
  const double bearing = scene_.robot_start.yaw_rad;
  for (int attempt = 0; attempt < cfg_.max_obstacle_attempts; ++attempt) {
    FloorObstacle o;
    o.size_m = Eigen::Vector3d(rng_.uniform(cfg_.obstacle_side_min_m, cfg_.obstacle_side_max_m),
                               rng_.uniform(cfg_.obstacle_side_min_m, cfg_.obstacle_side_max_m),
                               rng_.uniform(cfg_.obstacle_height_min_m, cfg_.obstacle_height_max_m));
    o.yaw_rad = rng_.uniform(-kPi, kPi);
    const double b = bearing + rng_.uniform(-cfg_.obstacle_max_bearing_offset_rad,
                                            cfg_.obstacle_max_bearing_offset_rad);
    const double d = rng_.uniform(robot_clear, cfg_.table_distance_m);
    o.center_xy_m = scene_.robot_start.position() + d * Eigen::Vector2d(std::cos(b), std::sin(b));
    const Rect r{o.center_xy_m, o.yaw_rad, 0.5 * o.size_m.head<2>()};
    if (pointRectDistance(scene_.robot_start.position(), r) < robot_clear) continue;
    if (rectRectDistance(r, table_rect) < cfg_.obstacle_table_clearance_m) continue;
    int free_sides = 0;
    for (int k = 0; k < 4; ++k) {
      const double ang = t.yaw_rad + 0.5 * kPi * k;
      const double half = (k % 2 == 0 ? t.top_size_m.x() : t.top_size_m.y()) * 0.5;
      const Eigen::Vector2d p =
          t.center_xy_m + (half + cfg_.table_approach_offset_m) * Eigen::Vector2d(std::cos(ang), std::sin(ang));
      if (pointRectDistance(p, r) >= robot_clear) ++free_sides;
    }
    if (free_sides < cfg_.min_free_table_sides) continue;
    scene_.obstacles.push_back(o);
    return;
  }
  std::ostringstream err;
  err << "generateScene(kind " << sceneKindName(cfg_.kind) << ", seed " << cfg_.seed
      << "): could not place the floor obstacle in " << cfg_.max_obstacle_attempts << " attempts";
  throw std::runtime_error(err.str());
}

Eigen::Quaterniond Generator::drawRest(const ObjectModel& m) {
  const auto n = static_cast<std::int64_t>(m.resting_orientations.size());
  std::int64_t k = 0;
  if (n > 1 && rng_.uniform01() < cfg_.lying_probability) k = rng_.uniformInt(1, n - 1);
  return m.resting_orientations[static_cast<std::size_t>(k)];
}

bool Generator::standsApart(const Placed& p) const {
  for (const auto& q : placed_) {
    if (q.model == nullptr) continue;
    switch (cfg_.object_spacing) {
      case ObjectSpacing::WorldAabb:
        if (detail::aabbOverlap(p.aabb, q.aabb)) return false;  // closed boxes: touching is too close
        break;
      case ObjectSpacing::TableAabb:
        if (detail::aabbOverlap(p.aabb_T, q.aabb_T)) return false;
        break;
      case ObjectSpacing::NoCollision:
        if (detail::intersects(p.collider, q.collider)) return false;
        break;
    }
  }
  return true;
}

std::optional<Placed> Generator::tryPose(const ObjectModel& m, const Eigen::Quaterniond& rest,
                                         double yaw, const Eigen::Vector2d& c_T) {
  const Table& t = scene_.table;
  Placed p;
  p.model = &m;
  p.pose.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) * rest).normalized();
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = p.pose.orientation.toRotationMatrix();
  const core::Aabb b0 = modelAabb(m, R);
  const Eigen::Vector2d c_W = tableToWorldXY(c_T);
  p.pose.position_m = Eigen::Vector3d(c_W.x() - b0.center().x(), c_W.y() - b0.center().y(),
                                      t.height_m + cfg_.rest_gap_m - b0.min_m.z());
  const Eigen::Isometry3d T_W_O = p.pose.T_W_O();
  // Footprint on the top, in the table frame.
  p.aabb_T = modelAabb(m, t.T_W_T().inverse() * T_W_O);
  const Eigen::Vector2d lim = 0.5 * t.top_size_m - Eigen::Vector2d::Constant(cfg_.table_edge_margin_m);
  if ((p.aabb_T.min_m.head<2>().array() < -lim.array()).any() ||
      (p.aabb_T.max_m.head<2>().array() > lim.array()).any())
    return std::nullopt;
  p.aabb = modelAabb(m, T_W_O);
  // The object's lowest point is above the top and its footprint inside it, so only the shape
  // rule needs the (costly) FCL shapes; the table check is kept there as a guard.
  if (cfg_.object_spacing == ObjectSpacing::NoCollision) {
    p.collider = detail::makeObjectCollider(cache_, m, T_W_O);
    for (const auto& tc : table_colliders_)
      if (detail::intersects(p.collider, tc)) return std::nullopt;
  }
  if (!standsApart(p)) return std::nullopt;
  return p;
}

bool Generator::placeHardTarget(std::size_t ti) {
  const ObjectModel& tm = *models_[ti];
  const double hs = 0.5 * square_m_;
  std::optional<Placed> tp;
  for (int a = 0; a < cfg_.max_object_attempts && !tp; ++a) {
    const Eigen::Quaterniond rest = drawRest(tm);
    const double yaw = rng_.uniform(-kPi, kPi);
    const Eigen::Vector2d c_T(rng_.uniform(hs - cfg_.hard_far_band_m, hs),
                              rng_.uniform(-cfg_.hard_lateral_fraction * hs, cfg_.hard_lateral_fraction * hs));
    tp = tryPose(tm, rest, yaw, c_T);
  }
  if (!tp) return false;
  placed_[ti] = *tp;
  target_ = static_cast<int>(ti);
  target_dist_ = distXY(tp->aabb);
  target_height_ = tp->aabb.size().z();
  return true;
}

bool Generator::placeOccluder(std::size_t ti) {
  // One of the two tallest other objects taller than the target, upright on the line.
  const std::size_t n = models_.size();
  std::vector<std::size_t> tall;
  for (std::size_t j = 0; j < n; ++j)
    if (j != ti && models_[j]->nominal_size_m.z() > target_height_) tall.push_back(j);
  std::stable_sort(tall.begin(), tall.end(), [&](std::size_t a, std::size_t b) {
    return models_[a]->nominal_size_m.z() > models_[b]->nominal_size_m.z();
  });
  if (tall.size() > 2) tall.resize(2);
  const std::size_t oi = tall[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<std::int64_t>(tall.size()) - 1))];
  const ObjectModel& om = *models_[oi];
  const Placed& tp = placed_[ti];
  const double hs = 0.5 * square_m_;
  const Eigen::Isometry3d T_T_W = scene_.table.T_W_T().inverse();
  const Eigen::Vector2d r_T = (T_T_W * Eigen::Vector3d(scene_.robot_start.x_m, scene_.robot_start.y_m, 0)).head<2>();
  const Eigen::Vector2d t_T = (T_T_W * tp.aabb.center()).head<2>();
  const Eigen::Vector2d u = (t_T - r_T).normalized();
  const Eigen::Vector2d nrm(-u.y(), u.x());
  std::optional<Placed> op;
  for (int a = 0; a < cfg_.max_object_attempts && !op; ++a) {
    const double yaw = rng_.uniform(-kPi, kPi);
    const double gap = rng_.uniform(cfg_.hard_occluder_min_gap_m, cfg_.hard_occluder_max_gap_m);
    const double jit = rng_.uniform(-cfg_.hard_occluder_jitter_m, cfg_.hard_occluder_jitter_m);
    const Eigen::Vector2d c_T = t_T - gap * u + jit * nrm;
    if (std::abs(c_T.x()) > hs || std::abs(c_T.y()) > hs) continue;
    op = tryPose(om, om.resting_orientations[0], yaw, c_T);
    if (op && !(distXY(op->aabb) < target_dist_ &&
                segmentHitsObjectXY(om, op->pose.T_W_O(), scene_.robot_start.position(),
                                    tp.aabb.center().head<2>())))
      op.reset();
  }
  if (!op) return false;
  placed_[oi] = *op;
  return true;
}

bool Generator::placeFree(std::size_t i) {
  const ObjectModel& m = *models_[i];
  const double hs = 0.5 * square_m_;
  const bool hard = cfg_.kind == SceneKind::ComplexOccluded;
  std::optional<Placed> p;
  for (int a = 0; a < cfg_.max_object_attempts && !p; ++a) {
    const Eigen::Quaterniond rest = drawRest(m);
    const double yaw = rng_.uniform(-kPi, kPi);
    const Eigen::Vector2d c_T(rng_.uniform(-hs, hs), rng_.uniform(-hs, hs));
    p = tryPose(m, rest, yaw, c_T);
    // Hard scenes: other candidates and anything taller than the target stay nearer.
    if (p && hard && (candidate_[i] || p->aabb.size().z() > target_height_) &&
        !(distXY(p->aabb) < target_dist_ - 0.005))
      p.reset();
  }
  if (!p) return false;
  placed_[i] = *p;
  return true;
}

std::optional<std::string> Generator::placeObjects() {
  const std::size_t n = models_.size();
  placed_.assign(n, Placed{});
  target_ = -1;
  target_dist_ = target_height_ = INFINITY;
  if (cfg_.kind == SceneKind::ComplexOccluded) {
    const auto cands = hardTargetCandidates(models_, candidate_);
    const std::size_t ti = cands[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<std::int64_t>(cands.size()) - 1))];
    if (!placeHardTarget(ti)) return models_[ti]->id;
    if (!placeOccluder(ti)) return "the occluder of " + models_[ti]->id;
  }
  // Larger objects first: they are the hardest to fit.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return models_[a]->nominal_size_m.prod() > models_[b]->nominal_size_m.prod();
  });
  for (const std::size_t i : order)
    if (placed_[i].model == nullptr && !placeFree(i)) return models_[i]->id;
  return std::nullopt;
}

void Generator::chooseTarget() {
  if (target_ >= 0) return;  // complex_occluded placed it
  double best = -1.0;
  for (std::size_t i = 0; i < placed_.size(); ++i) {
    if (!candidate_[i]) continue;
    const double d = distXY(placed_[i].aabb);
    if (d > best) {
      best = d;
      target_ = static_cast<int>(i);
    }
  }
}

void Generator::setRoughTargetBox() {
  const core::Aabb& tb = placed_[static_cast<std::size_t>(target_)].aabb;
  const Eigen::Vector3d shift(rng_.uniform(-cfg_.rough_target_offset_m, cfg_.rough_target_offset_m),
                              rng_.uniform(-cfg_.rough_target_offset_m, cfg_.rough_target_offset_m), 0.0);
  // The bottom stays the target's (where the robot sees the tabletop), so the TSDF placed on the
  // box starts just above the table, as in the reference.
  const double mxy = cfg_.rough_target_margin_xy_m;
  scene_.target_rough_box = {tb.min_m + shift - Eigen::Vector3d(mxy, mxy, 0.0),
                             tb.max_m + shift + Eigen::Vector3d(mxy, mxy, cfg_.rough_target_margin_top_m)};
}

Scene Generator::run() {
  scene_.kind = cfg_.kind;
  scene_.seed = cfg_.seed;
  scene_.floor_size_m = cfg_.floor_size_m;
  sampleTable();
  if (cfg_.kind != SceneKind::Simple) sampleObstacle();
  square_m_ = cfg_.kind == SceneKind::Simple ? cfg_.simple_square_m : cfg_.complex_square_m;

  const auto& ids = cfg_.kind == SceneKind::Simple ? cfg_.simple_object_ids : cfg_.complex_object_ids;
  for (const auto& id : ids) models_.push_back(&catalog_.at(id));
  candidate_ = targetCandidates(cfg_, models_);
  std::optional<std::string> failed;
  for (int attempt = 0; attempt < cfg_.max_scene_attempts; ++attempt) {
    failed = placeObjects();
    if (!failed) break;
  }
  if (failed) {
    std::ostringstream err;
    err << "generateScene(kind " << sceneKindName(cfg_.kind) << ", seed " << cfg_.seed
        << "): could not place '" << *failed << "' within " << cfg_.max_object_attempts
        << " attempts in each of " << cfg_.max_scene_attempts << " restarts";
    throw std::runtime_error(err.str());
  }
  chooseTarget();
  for (const auto& p : placed_) scene_.objects.push_back({p.model->id, p.pose});
  scene_.target_index = target_;
  setRoughTargetBox();
  return scene_;
}

}  // namespace

Scene generateScene(const SceneGenConfig& config, const ObjectCatalog& catalog) {
  const std::string err = config.validate();
  if (!err.empty()) throw std::invalid_argument("SceneGenConfig: " + err);
  const auto& ids = config.kind == SceneKind::Simple ? config.simple_object_ids : config.complex_object_ids;
  std::vector<const ObjectModel*> models;
  for (const auto& id : ids) {
    const ObjectModel* m = catalog.find(id);
    if (m == nullptr) throw std::invalid_argument("SceneGenConfig: unknown object id '" + id + "'");
    models.push_back(m);
  }
  const auto candidate = targetCandidates(config, models);
  if (std::find(candidate.begin(), candidate.end(), true) == candidate.end())
    throw std::invalid_argument(
        "SceneGenConfig: no object may be the target (catalogue and target_excluded_last_n)");
  if (config.kind == SceneKind::ComplexOccluded && hardTargetCandidates(models, candidate).empty())
    throw std::invalid_argument(
        "SceneGenConfig: complex_occluded needs a possible target with a taller object in the set");
  Generator g(config, catalog);
  return g.run();
}

double distanceFromStartXY(const Scene& scene, std::size_t i, const ObjectCatalog& catalog) {
  return (objectWorldAabb(scene, i, catalog).center().head<2>() - scene.robot_start.position()).norm();
}

}  // namespace apm::sim
