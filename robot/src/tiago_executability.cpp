#include "apm/robot/tiago_executability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "apm/robot/tiago_reachability.hpp"

namespace apm::robot {
namespace {

double segmentPointDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double boxPointDistance(const core::Aabb& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = (box.min_m - p).cwiseMax(p - box.max_m).cwiseMax(0.0);
  return d.norm();
}

// Whether capsule a-b of `radius` touches `world`.
bool capsuleTouches(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                    const core::ObservedWorld& world) {
  const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const double reach = radius + world.occupied_radius_m;
  for (const Eigen::Vector3d& p : world.occupied_W) {
    if (((p.array() < lo.array() - reach) || (p.array() > hi.array() + reach)).any()) continue;
    if (segmentPointDistance(a, b, p) <= reach) return true;
  }
  const int samples = std::max(2, static_cast<int>(std::ceil((b - a).norm() / (0.5 * radius))) + 1);
  for (const core::Aabb& box : world.boxes_W) {
    if (((hi.array() < box.min_m.array() - radius) || (lo.array() > box.max_m.array() + radius)).any())
      continue;
    for (int s = 0; s < samples; ++s)
      if (boxPointDistance(box, a + (b - a) * (double(s) / (samples - 1))) <= radius) return true;
  }
  return false;
}

}  // namespace

std::string TiagoExecutabilityConfig::validate() const {
  std::string err = ik.validate();
  if (!(arm_link_radius_m > 0.0) || !std::isfinite(arm_link_radius_m)) err += "arm_link_radius_m ";
  if (!(padding_m >= 0.0) || !std::isfinite(padding_m)) err += "padding_m ";
  if (!(wrist_length_m >= 0.0) || !std::isfinite(wrist_length_m)) err += "wrist_length_m ";
  return err;
}

JointVector tiagoHomeArmJoints() {
  JointVector q(7);
  q << -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;  // PAL's home pose (tiago-dual.md)
  return q;
}

TiagoExecutability::TiagoExecutability(std::shared_ptr<const TiagoModel> model,
                                       std::shared_ptr<const ReachabilityMap> map,
                                       const TiagoExecutabilityConfig& config)
    : model_(std::move(model)), map_(std::move(map)), config_(config) {
  if (!model_) throw std::invalid_argument("TiagoExecutability: no robot model");
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("TiagoExecutabilityConfig: " + err);
  for (const Arm arm : {Arm::Left, Arm::Right}) {
    const KinematicChain& chain = model_->armChain(arm);
    std::vector<Eigen::Isometry3d> frames;
    JointVector q = JointVector::Zero(kArmDof);
    q(0) = model_->torsoLower();
    chain.linkFrames(q, frames);
    T_T_7_[static_cast<std::size_t>(arm)] = frames[8].inverse() * frames[7];
  }
}

bool TiagoExecutability::wristTouches(Arm arm, const Eigen::Isometry3d& T_W_T,
                                      const core::ObservedWorld& world) const {
  const Eigen::Isometry3d T_W_7 = T_W_T * T_T_7_[static_cast<std::size_t>(arm)];
  return capsuleTouches(T_W_7.translation(), T_W_7 * Eigen::Vector3d(0, 0, config_.wrist_length_m),
                        config_.arm_link_radius_m + config_.padding_m, world);
}

bool TiagoExecutability::armTouches(Arm arm, const JointVector& q, const core::Pose2& base,
                                    const core::ObservedWorld& world) const {
  std::vector<Eigen::Isometry3d> frames;
  model_->armChain(arm).linkFrames(q, frames);
  const Eigen::Isometry3d T_W_B = base.toIsometry();
  const double radius = config_.arm_link_radius_m + config_.padding_m;
  // frames[1..7]: arm_1..arm_7 links (as ArmCollisionChecker's segments).
  for (std::size_t s = 0; s < 7; ++s) {
    const Eigen::Vector3d p0 = frames[s + 1].translation();
    const Eigen::Vector3d p1 = s + 1 < 7 ? frames[s + 2].translation()
                                         : Eigen::Vector3d(frames[7] * Eigen::Vector3d(0, 0, config_.wrist_length_m));
    if (capsuleTouches(T_W_B * p0, T_W_B * p1, radius, world)) return true;
  }
  return false;
}

bool TiagoExecutability::executable(const Eigen::Isometry3d& T_W_G, const core::Pose2& base,
                                    const core::ObservedWorld& world) const {
  Eigen::Isometry3d T_W_T = T_W_G;  // TIAGo grasping frame: x = approach
  T_W_T.linear() = T_W_G.linear() * tiagoFromVgnGraspRotation();
  const Eigen::Isometry3d T_B_T = base.toIsometry().inverse() * T_W_T;
  std::array<Arm, 2> arms{Arm::Right, Arm::Left};
  std::array<double, 2> score{1.0, 1.0};
  if (map_) {
    for (std::size_t a = 0; a < 2; ++a) score[a] = map_->query(arms[a], T_W_T, base);
    if (score[1] > score[0]) {
      std::swap(arms[0], arms[1]);
      std::swap(score[0], score[1]);
    }
  }
  for (std::size_t a = 0; a < 2; ++a) {
    if (!(score[a] > 0.0) || wristTouches(arms[a], T_W_T, world)) continue;
    const IkSolver ik(model_->armChain(arms[a]), config_.ik);
    core::Rng rng(config_.seed);
    JointVector seed(kArmDof);
    seed(0) = 0.5 * (model_->torsoLower() + model_->torsoUpper());
    seed.tail(7) = tiagoHomeArmJoints();
    const IkResult solved = ik.solve(T_B_T, seed, rng);
    if (!solved.ok()) continue;
    if (!armTouches(arms[a], solved.q, base, world)) return true;
    if (!config_.retry_top_torso) continue;
    JointVector high = solved.q;
    high(0) = model_->torsoUpper();
    const IkResult raised = ik.solve(T_B_T, high, rng, 1U);  // torso held at its top
    if (raised.ok() && !armTouches(arms[a], raised.q, base, world)) return true;
  }
  return false;
}

}  // namespace apm::robot
