#include "apm/sim/grasp_judge.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "approach_check.hpp"
#include "bullet_gripper.hpp"
#include "bullet_scene.hpp"
#include "bullet_world.hpp"

namespace apm::sim {
namespace {

int stepsFor(double duration_s, double dt_s) {
  return static_cast<int>(std::lround(duration_s / dt_s));
}

std::string metres(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << v << " m";
  return s.str();
}

bool isRigid(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

// "touching object 0 (004_sugar_box, the target), table top" or "touching nothing".
std::string fingerContacts(const physics::BulletWorld& world, const physics::BulletGripper& hand) {
  constexpr double kTouch_m = 5e-4;  // within half a millimetre counts as touching
  std::vector<const btCollisionObject*> seen;
  std::string out;
  for (int f = 0; f < 2; ++f)
    for (const auto* other : world.contactsOf(hand.finger(f), kTouch_m)) {
      bool dup = false;
      for (const auto* s : seen) dup = dup || s == other;
      if (dup) continue;
      seen.push_back(other);
      out += (out.empty() ? "" : ", ") + world.nameOf(other);
    }
  return "fingers touching " + (out.empty() ? std::string("nothing") : out);
}

}  // namespace

std::string GraspJudgeConfig::validate() const {
  std::ostringstream err;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) err << name << " must be positive; ";
  };
  const auto nonNegative = [&](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) err << name << " must be >= 0; ";
  };
  positive(static_friction, "static_friction");
  if (!(dynamic_friction >= 0.0 && dynamic_friction <= static_friction))
    err << "dynamic_friction must be in [0, static_friction]; ";
  positive(collision_margin_m, "collision_margin_m");
  positive(finger_force_n, "finger_force_n");
  positive(finger_mass_kg, "finger_mass_kg");
  positive(finger_close_speed_mps, "finger_close_speed_mps");
  positive(close_timeout_s, "close_timeout_s");
  positive(close_stall_speed_mps, "close_stall_speed_mps");
  positive(close_stall_time_s, "close_stall_time_s");
  nonNegative(pre_grasp_offset_m, "pre_grasp_offset_m");
  positive(lift_m, "lift_m");
  positive(lift_speed_mps, "lift_speed_mps");
  nonNegative(hold_duration_s, "hold_duration_s");
  if (!(success_lift_fraction > 0.0 && success_lift_fraction <= 1.0))
    err << "success_lift_fraction must be in (0, 1]; ";
  if (!(min_opening_fraction >= 0.0 && min_opening_fraction < 1.0))
    err << "min_opening_fraction must be in [0, 1); ";
  // Above ~0.02 s the 1 cm fingers tunnel and contacts jitter; the reference runs at 1/240 s.
  if (!(time_step_s > 0.0 && time_step_s <= 0.02)) err << "time_step_s must be in (0, 0.02]; ";
  if (solver_iterations < 1) err << "solver_iterations must be >= 1; ";
  nonNegative(reference_min_opening_m, "reference_min_opening_m");
  positive(gravity_mps2, "gravity_mps2");
  nonNegative(settle_duration_s, "settle_duration_s");
  if (tube_wall_segments < 8) err << "tube_wall_segments must be >= 8; ";
  return err.str();
}

const char* toString(GraspJudgement judgement) {
  switch (judgement) {
    case GraspJudgement::Success: return "success";
    case GraspJudgement::Slipped: return "slipped";
    case GraspJudgement::Collided: return "collided";
    case GraspJudgement::Missed: return "missed";
  }
  return "unknown";
}

namespace {

void checkInputs(const Scene& scene, const Eigen::Isometry3d& T_W_G, double width_m,
                 const core::GripperModel& gripper, const GraspJudgeConfig& config) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("GraspJudgeConfig: " + e);
  if (const std::string e = gripper.validate(); !e.empty())
    throw std::invalid_argument("GripperModel: " + e);
  if (!std::isfinite(width_m) || width_m < 0.0)
    throw std::invalid_argument("judgeGrasp: width_m must be finite and >= 0");
  if (!isRigid(T_W_G)) throw std::invalid_argument("judgeGrasp: T_W_G must be a rigid transform");
  if (scene.target_index < 0 || static_cast<std::size_t>(scene.target_index) >= scene.objects.size())
    throw std::out_of_range("judgeGrasp: target_index " + std::to_string(scene.target_index) +
                            " out of range");
}

// What the simulation measured, before any criterion reads it.
struct GraspTrial {
  double closed_opening_m = 0.0;
  bool stopped = false;          // the fingers stopped before the close timeout
  std::string closed_contacts;   // what the fingers touched when they stopped
  bool lifted = false;
  double final_opening_m = 0.0;  // after the lift and hold (= closed when not lifted)
  double target_lift_m = 0.0;
  std::string lifted_contacts;
  int sim_steps = 0;
};

// Steps 2-4: settle, close, and lift unless the fingers closed fully and lift_if_missed is off.
GraspTrial simulateGrasp(const Scene& scene, const Eigen::Isometry3d& T_W_G,
                         const core::GripperModel& gripper, const GraspJudgeConfig& config,
                         const ObjectCatalog& catalog, bool lift_if_missed) {
  const double dt = config.time_step_s;
  // Pairs multiply the bodies' coefficients: sqrt gives every pair exactly static_friction.
  const double body_friction = std::sqrt(config.static_friction);
  physics::BulletWorld world(config.gravity_mps2, config.solver_iterations);
  const physics::SceneBodies bodies = physics::addScene(
      world, scene, catalog, {config.collision_margin_m, config.tube_wall_segments}, body_friction);
  for (int k = 0, n = stepsFor(config.settle_duration_s, dt); k < n; ++k) world.step(dt);

  // Close until the opening stops changing: it moved less than close_stall_speed_mps *
  // close_stall_time_s over the last close_stall_time_s. (The gap, not each finger: two
  // independent force-bounded fingers holding an object can drift sideways together, and a box
  // squeezed slightly askew chatters by ~0.05 mm, neither of which changes the grasp.)
  physics::BulletGripper hand(world, T_W_G, gripper,
                              {config.finger_mass_kg, body_friction, config.collision_margin_m});
  hand.close(config.finger_close_speed_mps, config.finger_force_n);
  const auto window = static_cast<std::size_t>(std::max(1, stepsFor(config.close_stall_time_s, dt)));
  const double stall_m = config.close_stall_speed_mps * static_cast<double>(window) * dt;
  std::vector<double> openings{hand.opening_m()};  // one per step so far
  GraspTrial t;
  for (int k = 0, n = std::max(1, stepsFor(config.close_timeout_s, dt)); k < n && !t.stopped; ++k) {
    world.step(dt);
    openings.push_back(hand.opening_m());
    t.stopped = openings.size() > window &&
                std::abs(openings.back() - openings[openings.size() - 1 - window]) < stall_m;
  }
  t.closed_opening_m = hand.opening_m();
  t.closed_contacts = fingerContacts(world, hand);
  t.final_opening_m = t.closed_opening_m;
  t.sim_steps = world.steps();
  const bool missed = !(t.closed_opening_m > config.min_opening_fraction * gripper.max_opening_m);
  if (missed && !lift_if_missed) return t;

  // Lift the palm (smoothstep: no jerk at either end), keep squeezing, hold.
  const btRigidBody* target_body = bodies.objects[static_cast<std::size_t>(scene.target_index)];
  const double z0 = target_body->getWorldTransform().getOrigin().z();
  const int lift_steps = std::max(1, stepsFor(config.lift_m / config.lift_speed_mps, dt));
  for (int k = 1; k <= lift_steps; ++k) {
    const double u = static_cast<double>(k) / lift_steps;
    const double s = u * u * (3.0 - 2.0 * u);
    hand.setPose(Eigen::Translation3d(0, 0, config.lift_m * s) * T_W_G);
    world.step(dt);
  }
  for (int k = 0, n = stepsFor(config.hold_duration_s, dt); k < n; ++k) world.step(dt);
  t.lifted = true;
  t.final_opening_m = hand.opening_m();
  t.target_lift_m = target_body->getWorldTransform().getOrigin().z() - z0;
  t.lifted_contacts = fingerContacts(world, hand);
  t.sim_steps = world.steps();
  return t;
}

GraspJudgeResult collidedOnApproach(const std::vector<std::string>& hits,
                                    const core::GripperModel& gripper) {
  GraspJudgeResult r;
  r.judgement = GraspJudgement::Collided;
  r.final_opening_m = gripper.max_opening_m;
  r.closed_opening_m = gripper.max_opening_m;
  std::ostringstream detail;
  detail << "collided on the approach: ";
  for (std::size_t i = 0; i < hits.size(); ++i) detail << (i ? "; " : "") << hits[i];
  r.detail = detail.str();
  return r;
}

// The physical criterion on a trial whose approach was clear.
GraspJudgeResult physicalVerdict(const GraspTrial& t, double width_m,
                                 const core::GripperModel& gripper, const GraspJudgeConfig& config) {
  const double min_opening_m = config.min_opening_fraction * gripper.max_opening_m;
  GraspJudgeResult r;
  r.closed_opening_m = t.closed_opening_m;
  r.sim_steps = t.sim_steps;
  std::ostringstream detail;
  if (!(t.closed_opening_m > min_opening_m)) {
    r.judgement = GraspJudgement::Missed;
    r.final_opening_m = t.closed_opening_m;
    detail << "missed: fingers closed fully, opening " << metres(t.closed_opening_m)
           << " (not above " << metres(min_opening_m) << "; predicted width " << metres(width_m)
           << "); " << t.closed_contacts;
    r.detail = detail.str();
    return r;
  }
  r.final_opening_m = t.final_opening_m;
  r.target_lift_m = t.target_lift_m;
  const double needed_m = config.success_lift_fraction * config.lift_m;
  const bool carried = t.target_lift_m >= needed_m;
  const bool open = t.final_opening_m > min_opening_m;
  r.judgement = carried && open ? GraspJudgement::Success : GraspJudgement::Slipped;
  detail << "fingers " << (t.stopped ? "stopped" : "still moving after the close timeout") << " at "
         << metres(t.closed_opening_m) << " (predicted width " << metres(width_m) << ")"
         << "; after lifting " << metres(config.lift_m) << ": opening "
         << metres(t.final_opening_m) << ", target rose " << metres(t.target_lift_m) << " (needs "
         << metres(needed_m) << ")";
  if (!open) detail << ", fingers closed fully";
  detail << "; " << t.lifted_contacts;
  r.detail = std::string(toString(r.judgement)) + ": " + detail.str();
  return r;
}

// The reference criterion on a lifted trial: the fingers did not close fully.
GraspJudgeResult referenceVerdict(const GraspTrial& t, const GraspJudgeConfig& config) {
  GraspJudgeResult r;
  r.closed_opening_m = t.closed_opening_m;
  r.final_opening_m = t.final_opening_m;
  r.target_lift_m = t.target_lift_m;
  r.sim_steps = t.sim_steps;
  const bool open = t.final_opening_m > config.reference_min_opening_m;
  r.judgement = open ? GraspJudgement::Success : GraspJudgement::Missed;
  std::ostringstream detail;
  detail << toString(r.judgement) << " (reference): after lifting " << metres(config.lift_m)
         << " the fingers are " << metres(t.final_opening_m) << " apart ("
         << (open ? "above " : "not above ") << metres(config.reference_min_opening_m)
         << "), target rose " << metres(t.target_lift_m) << "; " << t.lifted_contacts;
  r.detail = detail.str();
  return r;
}

}  // namespace

GraspJudgeResult judgeGrasp(const Scene& scene, const Eigen::Isometry3d& T_W_G, double width_m,
                            const core::GripperModel& gripper, const GraspJudgeConfig& config,
                            const ObjectCatalog& catalog) {
  checkInputs(scene, T_W_G, width_m, gripper, config);
  const std::vector<std::string> hits =
      physics::approachCollisions(scene, T_W_G, gripper, config.pre_grasp_offset_m, catalog);
  if (!hits.empty()) return collidedOnApproach(hits, gripper);
  const GraspTrial trial = simulateGrasp(scene, T_W_G, gripper, config, catalog, false);
  return physicalVerdict(trial, width_m, gripper, config);
}

GraspJudgements judgeGraspBothCriteria(const Scene& scene, const Eigen::Isometry3d& T_W_G,
                                       double width_m, const core::GripperModel& gripper,
                                       const GraspJudgeConfig& config,
                                       const ObjectCatalog& catalog) {
  checkInputs(scene, T_W_G, width_m, gripper, config);
  const std::vector<std::string> hits =
      physics::approachCollisions(scene, T_W_G, gripper, config.pre_grasp_offset_m, catalog);
  const GraspTrial trial = simulateGrasp(scene, T_W_G, gripper, config, catalog, true);
  GraspJudgements out;
  out.physical = hits.empty() ? physicalVerdict(trial, width_m, gripper, config)
                              : collidedOnApproach(hits, gripper);
  out.reference = referenceVerdict(trial, config);
  return out;
}

}  // namespace apm::sim
