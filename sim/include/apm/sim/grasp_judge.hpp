#pragma once
// The physics grasp judge of the internal simulator: executes a grasp against the ground-truth
// scene the way VGN's and active_grasp's PyBullet simulations do (open gripper, approach from a
// pre-grasp pose, close with a bounded force, lift, check that the object came along), here with
// Bullet's C++ API in double precision (as PyBullet builds it).
//
// Sequence of judgeGrasp():
//  1. Approach: the open gripper (two finger boxes + palm, core::gripperBoxes) swept from the
//     pre-grasp pose (pre_grasp_offset_m back along -z_G) to the grasp pose must not intersect any
//     ground-truth geometry (floor, table, obstacles, every object including the target), else
//     Collided. The sweep is exact: each box translates along its own z axis, so its swept volume
//     is a longer box, tested with FCL against the primitive parts.
//  2. A Bullet world of the scene (static floor/table/obstacles, every object a dynamic body with
//     its model's mass) settles for settle_duration_s.
//  3. The palm is placed kinematically at the grasp pose; the two fingers (dynamic bodies on
//     prismatic 6-DOF constraints) close along +-y at finger_close_speed_mps with a motor whose
//     impulse is capped at finger_force_n * dt, until the opening stops changing. Opening below
//     min_opening_fraction * max_opening_m: Missed.
//  4. The palm rises lift_m (smoothstep profile), then holds. Success if the target's centre of
//     mass rose at least success_lift_fraction * lift_m and the fingers are still open beyond the
//     fraction; otherwise Slipped.
// Deterministic: a fresh single-threaded world per call, fixed steps; the same inputs give
// bit-identical results. Thread-safe (no shared mutable state), so sweeps may call it in parallel.
#include <string>

#include <Eigen/Geometry>

#include "apm/core/gripper_model.hpp"
#include "apm/sim/object_model.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace apm::sim {

struct GraspJudgeConfig {
  // Contact. Bullet has a single Coulomb coefficient and multiplies the two bodies' values; every
  // body gets sqrt(static_friction) so every pair (finger-object, object-table, object-object)
  // has exactly static_friction, as PhysX's "average" combine gives for equal materials.
  double static_friction = 0.7;     // reference (Isaac Sim) static friction
  // Not simulated: whether a grasp holds is a sticking question, decided by the static coefficient;
  // Bullet has no separate kinetic one (no rolling or spinning friction either, as in PhysX's
  // defaults). Checked to lie in [0, static_friction] so the config stays the reference's.
  double dynamic_friction = 0.6;    // reference (Isaac Sim) dynamic friction
  double collision_margin_m = 0.001;  // PyBullet's URDF default margin (Bullet's own 0.04 is huge)

  // Gripper (PAL gripper of TIAGo++). Each finger joint's URDF effort limit is 28 N
  // (pal_gripper_description: limit effort="28.0"), finger link 0.06 kg, 0.05 m/s.
  double finger_force_n = 28.0;          // bounded closing force per finger
  double finger_mass_kg = 0.06;          // per finger (PAL URDF)
  double finger_close_speed_mps = 0.05;  // per finger (PAL finger velocity)
  double close_timeout_s = 2.0;          // 0.04 m of travel needs 0.8 s at 0.05 m/s
  double close_stall_speed_mps = 0.002;  // the opening shrinking slower than this on average ...
  double close_stall_time_s = 0.1;       // ... over this long: the fingers have stopped

  // Approach, lift and the verdict.
  double pre_grasp_offset_m = 0.05;     // approach starts this far back along -z_G (VGN, reference)
  double lift_m = 0.05;                 // reference torso lift
  double lift_speed_mps = 0.04;         // mean; smoothstep profile peaks at 1.5x = 0.06 m/s,
                                        // under TIAGo's torso limit of 0.07 m/s
  double hold_duration_s = 0.5;         // after the lift, so a slow slip shows
  double success_lift_fraction = 0.6;   // target's rise >= this * lift_m: carried, not left behind
  double min_opening_fraction = 0.1;    // VGN: success needs opening > 10% of max
  // The reference criterion: the arm is teleported (no approach), and the grasp succeeds when the
  // two finger joints sum to more than this after the lift, whatever lies between them.
  double reference_min_opening_m = 0.005;

  // Simulation.
  double time_step_s = 1.0 / 240.0;     // PyBullet's default
  int solver_iterations = 50;           // PyBullet's default (Bullet's own is 10)
  double gravity_mps2 = 9.81;
  double settle_duration_s = 0.25;      // scene settles before the gripper appears
  int tube_wall_segments = 24;          // tubes (mug) as a ring of this many boxes + a bottom disc

  // Empty when usable, otherwise the offending fields.
  [[nodiscard]] std::string validate() const;
};

enum class GraspJudgement { Success, Slipped, Collided, Missed };

// "success", "slipped", "collided", "missed".
const char* toString(GraspJudgement judgement);

struct GraspJudgeResult {
  GraspJudgement judgement = GraspJudgement::Missed;
  std::string detail;            // in words: what collided with what, final opening, lift height
  double final_opening_m = 0.0;  // finger gap after lifting (after closing for Missed; open for
                                 // Collided)
  double closed_opening_m = 0.0; // finger gap when the fingers stopped closing (open: Collided)
  double target_lift_m = 0.0;    // target's centre-of-mass rise during lift + hold
  int sim_steps = 0;             // Bullet steps taken (0 when the approach collided)
};

// One grasp judged by both success criteria from a single simulation (steps 2-4 run whatever the
// approach check found, so the reference criterion, which teleports the arm, is judged too):
//  - physical: the sequence above (approach clear, target carried, fingers open);
//  - reference: the authors' rule, fingers not fully closed after the lift
//    (final opening > reference_min_opening_m); no approach, no lift height, any object.
struct GraspJudgements {
  GraspJudgeResult physical;
  GraspJudgeResult reference;
};

// T_W_G: the grasp in world, VGN convention (grasp.hpp). The target is scene.target_index.
// width_m: the detector's predicted opening; the gripper still opens fully (VGN 2020, the
// reference), so it is only checked and reported. Throws std::invalid_argument for an invalid
// config, gripper or width, std::out_of_range for a bad target index or unknown model id.
GraspJudgements judgeGraspBothCriteria(const Scene& scene, const Eigen::Isometry3d& T_W_G,
                                       double width_m, const core::GripperModel& gripper = {},
                                       const GraspJudgeConfig& config = {},
                                       const ObjectCatalog& catalog = ycbCatalog());

// The physical criterion alone; stops early when the approach collides or the fingers miss.
GraspJudgeResult judgeGrasp(const Scene& scene, const Eigen::Isometry3d& T_W_G, double width_m,
                            const core::GripperModel& gripper = {},
                            const GraspJudgeConfig& config = {},
                            const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
