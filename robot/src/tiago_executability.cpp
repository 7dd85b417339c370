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
    wrist_reach_[static_cast<std::size_t>(arm)] = wristReachOf(chain);
  }
}

TiagoExecutability::WristReach TiagoExecutability::wristReachOf(const KinematicChain& chain) {
  WristReach reach;  // reach_m = infinity: no bound
  const std::vector<ChainJoint>& joints = chain.joints();
  if (joints.size() != static_cast<std::size_t>(kArmDof) || joints[0].type != JointType::Prismatic)
    return reach;
  for (std::size_t j = 1; j < joints.size(); ++j)
    if (joints[j].type != JointType::Revolute && joints[j].type != JointType::Continuous) return reach;
  std::vector<Eigen::Isometry3d> frames;
  JointVector q = JointVector::Zero(kArmDof);
  q(0) = joints[0].lower;
  chain.linkFrames(q, frames);
  reach.shoulder_lo = frames[1].translation();
  // Each revolute joint's origin is fixed in the previous link, so these distances hold for any q.
  double sum = 0.0;
  for (std::size_t i = 1; i < 7; ++i) sum += (frames[i + 1].translation() - frames[i].translation()).norm();
  q(0) = joints[0].upper;  // the IK keeps the torso within the chain's limits
  chain.linkFrames(q, frames);
  reach.shoulder_hi = frames[1].translation();
  reach.reach_m = sum;
  return reach;
}

double TiagoExecutability::wristDistance(Arm arm, const Eigen::Isometry3d& T_B_T) const {
  const auto a = static_cast<std::size_t>(arm);
  const WristReach& reach = wrist_reach_[a];
  return segmentPointDistance(reach.shoulder_lo, reach.shoulder_hi, T_B_T * T_T_7_[a].translation());
}

double TiagoExecutability::wristReachLimit(Arm arm) const {
  const auto a = static_cast<std::size_t>(arm);
  // A solution within the IK's tolerances puts arm_7's origin this close to where the target
  // pose puts it (position error plus the rotation error's lever on it), plus rounding.
  const double slack = config_.ik.position_tolerance_m +
                       config_.ik.orientation_tolerance_rad * T_T_7_[a].translation().norm() + 1e-6;
  return wrist_reach_[a].reach_m + slack;
}

bool TiagoExecutability::wristOutOfReach(Arm arm, const Eigen::Isometry3d& T_B_T) const {
  return wristDistance(arm, T_B_T) > wristReachLimit(arm);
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

bool TiagoExecutability::armSolves(Arm arm, const Eigen::Isometry3d& T_B_T, const core::Pose2& base,
                                   const core::ObservedWorld& world) const {
  const IkSolver ik(model_->armChain(arm), config_.ik);
  core::Rng rng(config_.seed);
  JointVector seed(kArmDof);
  seed(0) = 0.5 * (model_->torsoLower() + model_->torsoUpper());
  seed.tail(7) = tiagoHomeArmJoints();
  const IkResult solved = ik.solve(T_B_T, seed, rng);
  if (!solved.ok()) return false;
  if (!armTouches(arm, solved.q, base, world)) return true;
  if (!config_.retry_top_torso) return false;
  JointVector high = solved.q;
  high(0) = model_->torsoUpper();
  const IkResult raised = ik.solve(T_B_T, high, rng, 1U);  // torso held at its top
  return raised.ok() && !armTouches(arm, raised.q, base, world);
}

bool TiagoExecutability::executable(const Eigen::Isometry3d& T_W_G, const core::Pose2& base,
                                    const core::ObservedWorld& world) const {
  Eigen::Isometry3d T_W_T = T_W_G;  // TIAGo grasping frame: x = approach
  T_W_T.linear() = T_W_G.linear() * tiagoFromVgnGraspRotation();
  const Eigen::Isometry3d T_B_T = base.toIsometry().inverse() * T_W_T;
  struct Candidate {
    Arm arm;
    double score;
    double wrist_m;  // wristDistance
  };
  std::array<Candidate, 2> arms{{{Arm::Right, 1.0, wristDistance(Arm::Right, T_B_T)},
                                 {Arm::Left, 1.0, wristDistance(Arm::Left, T_B_T)}}};
  if (map_)  // map_->query(arm, T_W_T, base), T_B_T being the pose it looks up
    for (Candidate& c : arms) c.score = map_->arm(c.arm).manipulability(T_B_T);
  // Each arm is checked on its own (its IK draws from a fresh Rng), so the answer does not depend
  // on the order, only the cost: the better score first; on a tie (always without a map), the
  // arm whose wrist target lies nearer its shoulder, the likelier to solve.
  if (arms[1].score > arms[0].score ||
      (arms[1].score == arms[0].score && arms[1].wrist_m < arms[0].wrist_m))
    std::swap(arms[0], arms[1]);
  for (const Candidate& c : arms) {
    // IK cannot succeed for a wrist out of reach: skipping it gives the same answer, cheaply.
    if (!(c.score > 0.0) || c.wrist_m > wristReachLimit(c.arm) || wristTouches(c.arm, T_W_T, world))
      continue;
    if (armSolves(c.arm, T_B_T, base, world)) return true;
  }
  return false;
}

}  // namespace apm::robot
