#include "apm/experiments/episode_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apm::experiments {

core::Pose2 backedOff(const core::Pose2& base_W, const Eigen::Vector3d& target_W,
                      double back_off_m) {
  Eigen::Vector2d away = base_W.position() - target_W.head<2>();
  if (away.norm() < 1e-9)
    away = -Eigen::Vector2d(std::cos(base_W.yaw_rad), std::sin(base_W.yaw_rad));
  const Eigen::Vector2d p = base_W.position() + back_off_m * away.normalized();
  return {p.x(), p.y(), std::atan2(-away.y(), -away.x())};
}

EpisodeOutcome episodeOutcomeOf(core::GraspOutcome outcome) {
  switch (outcome) {
    case core::GraspOutcome::Success: return EpisodeOutcome::Success;
    case core::GraspOutcome::Slipped: return EpisodeOutcome::Slipped;
    case core::GraspOutcome::Collided: return EpisodeOutcome::Collided;
    case core::GraspOutcome::Missed: return EpisodeOutcome::Missed;
    case core::GraspOutcome::NoIk: return EpisodeOutcome::NoIk;
    case core::GraspOutcome::NoArmPlan: return EpisodeOutcome::NoArmPlan;
    // A halted attempt executed nothing: the episode ends as an abort (the loop says "stopped").
    case core::GraspOutcome::Stopped: return EpisodeOutcome::Abort;
  }
  return EpisodeOutcome::Abort;
}

EpisodeLoop::EpisodeLoop(core::RobotPort& robot, core::Policy& policy,
                         const Eigen::Vector3d& target_W, EpisodeLoopConfig config)
    : robot_(&robot), policy_(&policy), target_W_(target_W), config_(config) {
  if (config_.max_views < 1) throw std::invalid_argument("EpisodeLoop: max_views must be >= 1");
  if (!(config_.back_off_m >= 0.0)) throw std::invalid_argument("EpisodeLoop: back_off_m must be >= 0");
}

bool EpisodeLoop::step(core::StepSnapshot* snapshot) {
  endIfStopped();
  if (finished_) return false;
  const core::Observation obs = robot_->observe();
  core::StepSnapshot local;
  core::StepSnapshot& snap = snapshot ? *snapshot : local;
  const core::Decision decision = policy_->step(obs, snap);
  last_decision_ = decision;
  const int step_index = result_.steps;
  ++result_.steps;
  ++result_.views;
  plan_ms_sum_ += snap.timings.total_ms;
  result_.plan_ms_max = std::max(result_.plan_ms_max, snap.timings.total_ms);
  result_.plan_ms_mean = plan_ms_sum_ / result_.steps;

  switch (decision.kind) {
    case core::DecisionKind::Move:
      result_.base_distance_m +=
          robot_->moveBase(decision.next_base_W, decision.look_at_W).base_distance_m;
      break;
    case core::DecisionKind::Grasp:
      executeGrasp(step_index, decision);
      break;
    case core::DecisionKind::Abort:
      finish(std::string("policy aborted: ") + core::toString(decision.abort_reason));
      break;
  }
  endIfStopped();
  // One view per step, max_views in all: a grasp decided on the last view (an IK failure, a
  // failed attempt) must not buy another.
  if (!finished_ && result_.steps >= config_.max_views)
    finish("view budget of " + std::to_string(config_.max_views) + " spent");
  return true;
}

void EpisodeLoop::executeGrasp(int step, const core::Decision& decision) {
  const core::GraspReport report = robot_->executeGrasp(decision.next_base_W, decision.grasp);
  result_.base_distance_m += report.base_distance_m;
  if (report.physical.outcome == core::GraspOutcome::Stopped) return;  // endIfStopped ends it
  result_.attempts.push_back({step, decision.grasp.quality,
                              episodeOutcomeOf(report.reference.outcome), report.reference.detail,
                              episodeOutcomeOf(report.physical.outcome), report.physical.detail});
  const core::GraspVerdict& decided = config_.criterion == SuccessCriterion::Reference
                                          ? report.reference
                                          : report.physical;
  const EpisodeOutcome outcome = episodeOutcomeOf(decided.outcome);
  if (outcome == EpisodeOutcome::Success) {
    result_.outcome = outcome;
    result_.detail = decided.detail;
    finished_ = true;
    return;
  }
  if (outcome == EpisodeOutcome::NoIk) return;  // the reference goes on after an IK failure
  // The reference after a failed grasp: forget the target's map, back off, go on.
  last_failure_ = outcome;
  last_failure_detail_ = decided.detail;
  policy_->forgetTarget();
  result_.base_distance_m +=
      robot_->moveBase(backedOff(decision.next_base_W, target_W_, config_.back_off_m), target_W_)
          .base_distance_m;
}

void EpisodeLoop::runToEnd() {
  while (step()) {
  }
}

void EpisodeLoop::stop() {
  stop_requested_.store(true);
  robot_->stop();
}

void EpisodeLoop::endIfStopped() {
  if (finished_ || !(stop_requested_.load() || robot_->stopped())) return;
  finish("stopped after " + std::to_string(result_.steps) + " steps");
}

void EpisodeLoop::finish(const std::string& end_reason) {
  finished_ = true;
  // An episode whose executed grasp failed ended in grasp failure (GFR), whatever ended it.
  result_.outcome = last_failure_ ? *last_failure_ : EpisodeOutcome::Abort;
  result_.detail = last_failure_ ? last_failure_detail_ + "; then " + end_reason : end_reason;
}

}  // namespace apm::experiments
