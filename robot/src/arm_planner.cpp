#include "apm/robot/arm_planner.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

namespace apm::robot {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL's samples drawn from our seeded Rng, so a plan is reproducible from the caller's seed.
class RngStateSampler : public ob::StateSampler {
 public:
  RngStateSampler(const ob::StateSpace* space, core::Rng& rng) : ob::StateSampler(space), rng_(rng) {}
  void sampleUniform(ob::State* state) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i) v[i] = rng_.uniform(b.low[i], b.high[i]);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const auto* n = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v[i] = std::clamp(n[i] + rng_.uniform(-distance, distance), b.low[i], b.high[i]);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const auto* m = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v[i] = std::clamp(rng_.normal(m[i], stddev), b.low[i], b.high[i]);
  }

 private:
  core::Rng& rng_;
};

ArmPlan fail(ArmPlanStatus status, std::string reason) {
  ArmPlan plan;
  plan.status = status;
  plan.reason = std::move(reason);
  return plan;
}

}  // namespace

std::string ArmPlannerConfig::validate() const {
  std::ostringstream err;
  if (!(time_budget_s > 0.0)) err << "time_budget_s must be positive; ";
  if (!(pre_grasp_offset_m >= 0.0)) err << "pre_grasp_offset_m must be >= 0; ";
  if (grasp_ik_candidates < 1) err << "grasp_ik_candidates must be >= 1; ";
  if (!(edge_resolution_rad > 0.0)) err << "edge_resolution_rad must be positive; ";
  if (shortcut_attempts < 0) err << "shortcut_attempts must be >= 0; ";
  err << ik.validate();
  return err.str();
}

const char* toString(ArmPlanStatus status) {
  switch (status) {
    case ArmPlanStatus::Success: return "success";
    case ArmPlanStatus::InvalidInput: return "invalid input";
    case ArmPlanStatus::StartInCollision: return "start in collision";
    case ArmPlanStatus::NoIk: return "no IK solution";
    case ArmPlanStatus::GoalInCollision: return "goal in collision";
    case ArmPlanStatus::Timeout: return "timeout";
    case ArmPlanStatus::ApproachBlocked: return "approach blocked";
  }
  return "?";
}

bool segmentFree(const ArmCollisionChecker& checker, const JointVector& a, const JointVector& b,
                 double resolution_rad) {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int steps = std::max(1, static_cast<int>(std::ceil(span / resolution_rad)));
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    if (checker.inCollision(a + t * (b - a))) return false;
  }
  return true;
}

ArmPlan planArmToGrasp(const TiagoModel& model, Arm arm, const core::Pose2& base,
                       const ArmCollisionChecker& checker, const JointVector& q_arm_start,
                       const Eigen::Isometry3d& T_W_G, core::Rng& rng,
                       const ArmPlannerConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::string err = config.validate(); !err.empty())
    return fail(ArmPlanStatus::InvalidInput, "ArmPlannerConfig: " + err);
  const KinematicChain& chain = model.armChain(arm);
  JointVector q_full(kArmDof);
  q_full[0] = checker.torso();
  if (q_arm_start.size() != 7) return fail(ArmPlanStatus::InvalidInput, "start must have 7 arm joints");
  q_full.tail(7) = q_arm_start;
  if (!chain.withinLimits(q_full, 1e-6))
    return fail(ArmPlanStatus::InvalidInput, "start configuration outside the joint limits");
  if (std::string hit = checker.describeCollision(q_arm_start); !hit.empty())
    return fail(ArmPlanStatus::StartInCollision, "start in collision: " + hit);

  // Grasp and pre-grasp IK with the torso held (bit 0), seeded from the start, then at random.
  const Eigen::Isometry3d T_B_G = base.toIsometry().inverse() * T_W_G;
  Eigen::Isometry3d T_B_pre = T_B_G;
  T_B_pre.translation() -= config.pre_grasp_offset_m * T_B_G.linear().col(0);
  const IkSolver solver(chain, config.ik);
  JointVector q_grasp, q_pre;
  bool any_ik = false;
  std::string last_hit;
  for (int c = 0; c < config.grasp_ik_candidates && q_pre.size() == 0; ++c) {
    JointVector seed = q_full;
    if (c > 0)
      for (int i = 1; i < kArmDof; ++i) seed[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
    const IkResult grasp = solver.solve(T_B_G, seed, rng, 1U);
    if (!grasp.ok()) continue;
    const IkResult pre = solver.solve(T_B_pre, grasp.q, rng, 1U);  // close to the grasp solution
    if (!pre.ok()) continue;
    any_ik = true;
    const JointVector g7 = grasp.q.tail(7), p7 = pre.q.tail(7);
    last_hit = checker.describeCollision(g7);
    if (last_hit.empty()) last_hit = checker.describeCollision(p7);
    if (!last_hit.empty()) continue;
    if (!segmentFree(checker, p7, g7, config.edge_resolution_rad)) {
      last_hit = "approach segment";
      continue;
    }
    q_grasp = g7;
    q_pre = p7;
  }
  if (q_pre.size() == 0) {
    if (!any_ik)
      return fail(ArmPlanStatus::NoIk, "no IK solution for the grasp and pre-grasp with the torso at " +
                                           std::to_string(checker.torso()) + " m");
    if (last_hit == "approach segment")
      return fail(ArmPlanStatus::ApproachBlocked, "every pre-grasp -> grasp approach collides");
    return fail(ArmPlanStatus::GoalInCollision, "all grasp IK solutions collide: " + last_hit);
  }

  // RRTConnect start -> pre-grasp.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::RealVectorStateSpace>(7);
  ob::RealVectorBounds bounds(7);
  for (int i = 0; i < 7; ++i) {
    bounds.setLow(static_cast<unsigned>(i), chain.lowerLimits()[i + 1]);
    bounds.setHigh(static_cast<unsigned>(i), chain.upperLimits()[i + 1]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [&rng](const ob::StateSpace* s) { return std::make_shared<RngStateSampler>(s, rng); });
  og::SimpleSetup setup(space);
  auto toVector = [](const ob::State* s) {
    JointVector q(7);
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < 7; ++i) q[i] = v[i];
    return q;
  };
  setup.setStateValidityChecker([&](const ob::State* s) { return !checker.inCollision(toVector(s)); });
  // OMPL's resolution is a fraction of the space extent; convert from radians.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      config.edge_resolution_rad / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < 7; ++i) {
    start[static_cast<unsigned>(i)] = q_arm_start[i];
    goal[static_cast<unsigned>(i)] = q_pre[i];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerStatus solved = setup.solve(config.time_budget_s);
  if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
    std::ostringstream why;
    why << "RRTConnect found no path to the pre-grasp within " << config.time_budget_s << " s";
    ArmPlan plan = fail(ArmPlanStatus::Timeout, why.str());
    plan.planning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }
  std::vector<JointVector> path;
  for (const ob::State* s : setup.getSolutionPath().getStates()) path.push_back(toVector(s));

  // Shortcutting: replace random sub-paths by straight segments when those are free.
  for (int k = 0; k < config.shortcut_attempts && path.size() > 2; ++k) {
    const auto n = static_cast<std::int64_t>(path.size());
    std::int64_t i = rng.uniformInt(0, n - 1), j = rng.uniformInt(0, n - 1);
    if (i > j) std::swap(i, j);
    if (j - i < 2) continue;
    if (segmentFree(checker, path[static_cast<std::size_t>(i)], path[static_cast<std::size_t>(j)],
                    config.edge_resolution_rad))
      path.erase(path.begin() + i + 1, path.begin() + j);
  }
  ArmPlan plan;
  plan.status = ArmPlanStatus::Success;
  plan.path = std::move(path);
  plan.pre_grasp_index = plan.path.size() - 1;
  plan.path.push_back(q_grasp);
  plan.planning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace apm::robot
