#pragma once
// Lets a scene's objects come to rest under gravity in Bullet (the grasp judge's physics), as
// VGN's data generator lets dropped objects settle before it renders a scene. Static geometry:
// the floor, the table, the floor obstacles and optional extra boxes (e.g. the walls of a bin the
// objects are dropped into). Objects start at rest at their given poses; every
// check_interval_s the simulation stops if every object moves slower than rest_speed_mps.
// Deterministic: a fresh single-threaded world per call, fixed steps.
#include <string>
#include <vector>

#include "apm/sim/object_model.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/ycb_catalog.hpp"

namespace apm::sim {

struct SettleConfig {
  // Contact and integration as the grasp judge's defaults (grasp_judge.hpp).
  double static_friction = 0.7;
  double collision_margin_m = 0.001;
  int tube_wall_segments = 24;
  double time_step_s = 1.0 / 240.0;
  int solver_iterations = 50;
  double gravity_mps2 = 9.81;
  // Rest test (VGN's wait_for_objects_to_rest: 60 steps between checks, 0.01 m/s, 2 s).
  double check_interval_s = 0.25;
  double rest_speed_mps = 0.01;   // linear speed of each object's centre of mass
  double timeout_s = 2.0;

  // Empty when usable, otherwise the offending fields.
  [[nodiscard]] std::string validate() const;
};

struct SettleResult {
  Scene scene;          // the input with every object at its final pose
  bool rested = false;  // every object came below rest_speed_mps before the timeout
  int sim_steps = 0;
};

// Throws std::invalid_argument for an invalid config, std::out_of_range for an unknown model id.
SettleResult settleObjects(const Scene& scene, const std::vector<OrientedBox>& extra_static_boxes,
                           const SettleConfig& config = {},
                           const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
