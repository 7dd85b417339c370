#include "grasp_execution.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "apm/robot/arm_collision.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/robot/tiago_reachability.hpp"
#include "apm/sim/mesh_primitives.hpp"

namespace apm::experiments {
namespace {

// The simulator's truth the arm must avoid: table, floor obstacles and every object but the
// target (the fingers close on the target; the judge checks the gripper against it).
robot::CollisionScene armCollisionScene(const sim::Scene& scene) {
  robot::CollisionScene out;
  for (const auto& box : sim::obstacleBoxes(scene, true))
    out.meshes_W.push_back(sim::makeBoxMesh(box.size_m).transformed(box.T_W_B));
  auto objects = sim::objectWorldMeshes(scene);
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (static_cast<int>(i) != scene.target_index) out.meshes_W.push_back(std::move(objects[i]));
  return out;
}

core::GraspOutcome outcomeOf(robot::ArmPlanStatus status) {
  switch (status) {
    case robot::ArmPlanStatus::Success: return core::GraspOutcome::Success;
    case robot::ArmPlanStatus::NoIk: return core::GraspOutcome::NoIk;
    // The arm or gripper would hit the scene at the grasp or along the approach.
    case robot::ArmPlanStatus::GoalInCollision:
    case robot::ArmPlanStatus::ApproachBlocked: return core::GraspOutcome::Collided;
    case robot::ArmPlanStatus::StartInCollision:
    case robot::ArmPlanStatus::Timeout:
    case robot::ArmPlanStatus::InvalidInput: return core::GraspOutcome::NoArmPlan;
  }
  return core::GraspOutcome::NoArmPlan;
}

core::GraspOutcome outcomeOf(sim::GraspJudgement j) {
  switch (j) {
    case sim::GraspJudgement::Success: return core::GraspOutcome::Success;
    case sim::GraspJudgement::Slipped: return core::GraspOutcome::Slipped;
    case sim::GraspJudgement::Collided: return core::GraspOutcome::Collided;
    case sim::GraspJudgement::Missed: return core::GraspOutcome::Missed;
  }
  return core::GraspOutcome::Missed;
}


struct Candidate {
  robot::Arm arm;
  core::Pose2 base;
  double score;
};

std::string describe(const Candidate& c, double torso_m) {
  return std::string(robot::armName(c.arm)) + " arm, yaw " + std::to_string(c.base.yaw_rad) +
         " rad, torso " + std::to_string(torso_m) + " m";
}

// Offsets 0, +d, -d, +2d, ... of yaw k (d = 2 pi / count), so the base's own yaw comes first.
core::Pose2 turnedInPlace(const core::Pose2& base, int k, int count) {
  const int step = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
  core::Pose2 b = base;
  b.yaw_rad = core::wrapAngle(base.yaw_rad + step * 2.0 * std::numbers::pi / count);
  return b;
}

// The authors' baselines: the left arm at every yaw, the base's own first. Their IK over base yaw
// and arm starts at one yaw and restarts from random configurations, the yaw included, so every
// yaw is tried in the end.
std::vector<Candidate> leftArmOwnYawFirst(const core::Pose2& base, const GraspExecutionConfig& config,
                                          int count) {
  std::vector<Candidate> candidates;
  for (int k = 0; k < count; ++k)
    candidates.push_back({robot::Arm::Left, turnedInPlace(base, k, config.base_yaw_count), 0.0});
  return candidates;
}

// The map orders both arms x the yaws, best first (the policy's own yaw first on ties, then the
// right arm), none the map rates unreachable; at most max_candidates.
std::vector<Candidate> rankedByReachability(const robot::ReachabilityMap* reachability,
                                            const core::Pose2& base, const Eigen::Isometry3d& T_W_T,
                                            const GraspExecutionConfig& config) {
  std::vector<Candidate> candidates;
  for (int k = 0; k < config.base_yaw_count; ++k) {
    const core::Pose2 b = turnedInPlace(base, k, config.base_yaw_count);
    for (const robot::Arm arm : {robot::Arm::Right, robot::Arm::Left}) {
      const double score = reachability ? reachability->query(arm, T_W_T, b) : 0.0;
      if (reachability && !(score > 0.0)) continue;
      candidates.push_back({arm, b, score});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (static_cast<int>(candidates.size()) > config.max_candidates)
    candidates.resize(static_cast<std::size_t>(config.max_candidates));
  return candidates;
}

// (arm, base yaw) pairs as config.arm_candidates says. A grasp the map rates unreachable from
// every yaw is still tried as the authors' IK tries it (left arm, seeded at the base's yaw): the
// map is a sampled approximation, the IK decides.
std::vector<Candidate> armCandidates(const robot::ReachabilityMap* reachability,
                                     const core::Pose2& base, const Eigen::Isometry3d& T_W_T,
                                     const GraspExecutionConfig& config) {
  const int all_yaws = config.base_yaw_count;
  if (config.arm_candidates == ArmCandidates::LeftArmOwnYawFirst)
    return leftArmOwnYawFirst(base, config, all_yaws);
  if (config.arm_candidates == ArmCandidates::LeftArmNearOwnYaw)
    return leftArmOwnYawFirst(base, config, std::min(all_yaws, config.max_candidates));
  std::vector<Candidate> ranked = rankedByReachability(reachability, base, T_W_T, config);
  return ranked.empty() ? leftArmOwnYawFirst(base, config, all_yaws) : ranked;
}

// The reference's arm placement: IK at the fixed torso, no collision model. Empty when no
// candidate has a solution, else the candidate that has one.
std::optional<std::string> referenceArmPlacement(const robot::TiagoModel& model,
                                                 const std::vector<Candidate>& candidates,
                                                 const Eigen::Isometry3d& T_W_T, core::Rng& rng,
                                                 const GraspExecutionConfig& config) {
  const double torso_m =
      std::clamp(config.reference_torso_m, model.torsoLower(), model.torsoUpper());
  for (const Candidate& c : candidates) {
    const robot::IkSolver ik(model.armChain(c.arm), config.reference_ik);
    robot::JointVector seed(robot::kArmDof);
    seed(0) = torso_m;
    seed.tail(7) = homeArmJoints();
    constexpr std::uint32_t kLockTorso = 1u;
    if (ik.solve(c.base.toIsometry().inverse() * T_W_T, seed, rng, kLockTorso).ok())
      return describe(c, torso_m);
  }
  return std::nullopt;
}

// Our arm motion: IK over torso + arm, then OMPL + FCL against the scene's truth at the IK torso
// and at the highest one. Success means the arm reached the grasp (the judge decides the rest);
// otherwise the most informative failure: collision beats timeout beats no IK.
core::GraspVerdict physicalArmMotion(const std::shared_ptr<const robot::TiagoModel>& model,
                                   const sim::Scene& scene, const std::vector<Candidate>& candidates,
                                   const Eigen::Isometry3d& T_W_T, core::Rng& rng,
                                   const GraspExecutionConfig& config) {
  auto rank = [](core::GraspOutcome o) {
    return o == core::GraspOutcome::Collided ? 3 : o == core::GraspOutcome::NoArmPlan ? 2 : 1;
  };
  core::GraspVerdict best{core::GraspOutcome::NoIk, "no IK from any of " +
                                                  std::to_string(candidates.size()) +
                                                  " arm/yaw candidates"};
  const robot::CollisionScene collision_scene = armCollisionScene(scene);
  for (const Candidate& c : candidates) {
    // Torso height: IK over torso + arm from the home pose at mid torso; then the highest torso,
    // which lifts the elbow clear of the table for low grasps.
    const robot::IkSolver ik(model->armChain(c.arm), config.torso_ik);
    robot::JointVector seed(robot::kArmDof);
    seed(0) = 0.5 * (model->torsoLower() + model->torsoUpper());
    seed.tail(7) = homeArmJoints();
    const robot::IkResult solved = ik.solve(c.base.toIsometry().inverse() * T_W_T, seed, rng);
    if (!solved.ok()) continue;
    for (const double torso_m : {solved.q(0), model->torsoUpper()}) {
      auto built = robot::ArmCollisionChecker::create(model, c.arm, c.base, torso_m,
                                                      collision_scene, config.arm_collision);
      if (!built.ok()) return {core::GraspOutcome::NoArmPlan, "collision model: " + built.error};
      const robot::ArmPlan plan = robot::planArmToGrasp(*model, c.arm, c.base, *built.checker,
                                                        homeArmJoints(), T_W_T, rng,
                                                        config.arm_planner);
      if (plan.ok()) return {core::GraspOutcome::Success, describe(c, torso_m)};
      const core::GraspOutcome o = outcomeOf(plan.status);
      if (rank(o) >= rank(best.outcome)) best = {o, describe(c, torso_m) + ": " + plan.reason};
    }
  }
  return best;
}

core::GraspVerdict verdictOf(const std::string& who, const sim::GraspJudgeResult& judged) {
  return {outcomeOf(judged.judgement), who + ": " + judged.detail};
}
}  // namespace

const char* toString(ArmCandidates candidates) {
  switch (candidates) {
    case ArmCandidates::RankedByReachability: return "ranked_by_reachability";
    case ArmCandidates::LeftArmOwnYawFirst: return "left_arm_own_yaw_first";
    case ArmCandidates::LeftArmNearOwnYaw: return "left_arm_near_own_yaw";
  }
  return "unknown";
}

ArmCandidates armCandidatesFromString(const std::string& name) {
  for (const ArmCandidates c : {ArmCandidates::RankedByReachability, ArmCandidates::LeftArmOwnYawFirst,
                                ArmCandidates::LeftArmNearOwnYaw})
    if (name == toString(c)) return c;
  throw std::invalid_argument("unknown arm_candidates '" + name +
                              "' (known: ranked_by_reachability, left_arm_own_yaw_first, "
                              "left_arm_near_own_yaw)");
}

std::string GraspExecutionConfig::validate() const {
  std::string err;
  if (const auto e = arm_planner.validate(); !e.empty()) err += "arm_planner: " + e;
  if (const auto e = torso_ik.validate(); !e.empty()) err += "torso_ik: " + e;
  if (const auto e = judge.validate(); !e.empty()) err += "judge: " + e;
  if (const auto e = gripper.validate(); !e.empty()) err += "gripper: " + e;
  if (base_yaw_count < 1 || base_yaw_count > 64) err += "base_yaw_count must be in [1, 64]; ";
  if (max_candidates < 1 || max_candidates > 128) err += "max_candidates must be in [1, 128]; ";
  if (const auto e = reference_ik.validate(); !e.empty()) err += "reference_ik: " + e;
  if (!std::isfinite(reference_torso_m)) err += "reference_torso_m must be finite; ";
  return err;
}

robot::JointVector homeArmJoints() {
  robot::JointVector q(7);
  q << -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;  // PAL's home pose (tiago-dual.md)
  return q;
}

core::GraspReport executeGrasp(const std::shared_ptr<const robot::TiagoModel>& model,
                                  const robot::ReachabilityMap* reachability,
                                  const sim::Scene& scene, const core::Pose2& base,
                                  const core::Grasp& grasp, core::Rng& rng,
                                  const GraspExecutionConfig& config) {
  Eigen::Isometry3d T_W_T = grasp.T_W_G;  // TIAGo grasping frame: x = approach
  T_W_T.linear() = grasp.T_W_G.linear() * robot::tiagoFromVgnGraspRotation();

  const std::vector<Candidate> candidates = armCandidates(reachability, base, T_W_T, config);
  core::GraspReport result;
  const std::optional<std::string> placed =
      referenceArmPlacement(*model, candidates, T_W_T, rng, config);
  result.reference = {core::GraspOutcome::NoIk,
                      "no IK at the reference torso from any of " +
                          std::to_string(candidates.size()) + " arm/yaw candidates"};
  result.physical = physicalArmMotion(model, scene, candidates, T_W_T, rng, config);
  const bool arm_reached = result.physical.outcome == core::GraspOutcome::Success;
  if (!placed && !arm_reached) return result;

  const sim::GraspJudgements judged =
      sim::judgeGraspBothCriteria(scene, grasp.T_W_G, grasp.width_m, config.gripper, config.judge);
  if (placed) result.reference = verdictOf(*placed, judged.reference);
  if (arm_reached) result.physical = verdictOf(result.physical.detail, judged.physical);
  return result;
}

}  // namespace apm::experiments
