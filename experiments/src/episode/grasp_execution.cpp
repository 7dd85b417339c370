#include "grasp_execution.hpp"

#include <algorithm>
#include <array>
#include <memory>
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

EpisodeOutcome outcomeOf(robot::ArmPlanStatus status) {
  switch (status) {
    case robot::ArmPlanStatus::Success: return EpisodeOutcome::Success;
    case robot::ArmPlanStatus::NoIk: return EpisodeOutcome::NoIk;
    // The arm or gripper would hit the scene at the grasp or along the approach.
    case robot::ArmPlanStatus::GoalInCollision:
    case robot::ArmPlanStatus::ApproachBlocked: return EpisodeOutcome::Collided;
    case robot::ArmPlanStatus::StartInCollision:
    case robot::ArmPlanStatus::Timeout:
    case robot::ArmPlanStatus::InvalidInput: return EpisodeOutcome::NoArmPlan;
  }
  return EpisodeOutcome::NoArmPlan;
}

EpisodeOutcome outcomeOf(sim::GraspJudgement j) {
  switch (j) {
    case sim::GraspJudgement::Success: return EpisodeOutcome::Success;
    case sim::GraspJudgement::Slipped: return EpisodeOutcome::Slipped;
    case sim::GraspJudgement::Collided: return EpisodeOutcome::Collided;
    case sim::GraspJudgement::Missed: return EpisodeOutcome::Missed;
  }
  return EpisodeOutcome::Missed;
}

}  // namespace

std::string GraspExecutionConfig::validate() const {
  std::string err;
  if (const auto e = arm_planner.validate(); !e.empty()) err += "arm_planner: " + e;
  if (const auto e = torso_ik.validate(); !e.empty()) err += "torso_ik: " + e;
  if (const auto e = judge.validate(); !e.empty()) err += "judge: " + e;
  if (const auto e = gripper.validate(); !e.empty()) err += "gripper: " + e;
  return err;
}

robot::JointVector homeArmJoints() {
  robot::JointVector q(7);
  q << -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;  // PAL's home pose (tiago-dual.md)
  return q;
}

GraspExecutionResult executeGrasp(const std::shared_ptr<const robot::TiagoModel>& model,
                                  const robot::ReachabilityMap* reachability,
                                  const sim::Scene& scene, const core::Pose2& base,
                                  const core::Grasp& grasp, core::Rng& rng,
                                  const GraspExecutionConfig& config) {
  GraspExecutionResult result;
  Eigen::Isometry3d T_W_T = grasp.T_W_G;  // TIAGo grasping frame: x = approach
  T_W_T.linear() = grasp.T_W_G.linear() * robot::tiagoFromVgnGraspRotation();

  // The arm the map rates higher first (ties: right, the reference's default arm).
  std::array<robot::Arm, 2> arms{robot::Arm::Right, robot::Arm::Left};
  if (reachability && reachability->query(robot::Arm::Left, T_W_T, base) >
                          reachability->query(robot::Arm::Right, T_W_T, base))
    std::swap(arms[0], arms[1]);

  const robot::CollisionScene collision_scene = armCollisionScene(scene);
  const Eigen::Isometry3d T_B_T = base.toIsometry().inverse() * T_W_T;
  std::string ik_failures;
  for (const robot::Arm arm : arms) {
    result.arm = robot::armName(arm);
    // Torso height: IK over torso + arm from the home pose at mid torso.
    const robot::IkSolver ik(model->armChain(arm), config.torso_ik);
    robot::JointVector seed(robot::kArmDof);
    seed(0) = 0.5 * (model->torsoLower() + model->torsoUpper());
    seed.tail(7) = homeArmJoints();
    const robot::IkResult solved = ik.solve(T_B_T, seed, rng);
    if (!solved.ok()) {
      ik_failures += std::string(robot::armName(arm)) + " arm: " + solved.reason + "; ";
      continue;
    }
    result.torso_m = solved.q(0);
    auto built =
        robot::ArmCollisionChecker::create(model, arm, base, result.torso_m, collision_scene,
                                           config.arm_collision);
    if (!built.ok()) {
      result.outcome = EpisodeOutcome::NoArmPlan;
      result.detail = "collision model: " + built.error;
      return result;
    }
    const robot::ArmPlan plan = robot::planArmToGrasp(*model, arm, base, *built.checker,
                                                      homeArmJoints(), T_W_T, rng,
                                                      config.arm_planner);
    result.planning_s = plan.planning_s;
    if (!plan.ok()) {
      result.outcome = outcomeOf(plan.status);
      result.detail = std::string(robot::armName(arm)) + " arm: " + plan.reason;
      if (plan.status == robot::ArmPlanStatus::NoIk) {  // the other arm may still reach
        ik_failures += result.detail + "; ";
        continue;
      }
      return result;
    }
    const sim::GraspJudgeResult judged =
        sim::judgeGrasp(scene, grasp.T_W_G, grasp.width_m, config.gripper, config.judge);
    result.outcome = outcomeOf(judged.judgement);
    result.detail = std::string(robot::armName(arm)) + " arm, torso " +
                    std::to_string(result.torso_m) + " m: " + judged.detail;
    return result;
  }
  result.outcome = EpisodeOutcome::NoIk;
  result.detail = "no IK: " + ik_failures;
  return result;
}

}  // namespace apm::experiments
