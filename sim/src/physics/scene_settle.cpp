#include "apm/sim/scene_settle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bullet_scene.hpp"
#include "bullet_world.hpp"
#include "object_shape.hpp"

namespace apm::sim {

std::string SettleConfig::validate() const {
  std::ostringstream err;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) err << name << " must be positive; ";
  };
  positive(static_friction, "static_friction");
  positive(collision_margin_m, "collision_margin_m");
  if (tube_wall_segments < 8) err << "tube_wall_segments must be >= 8; ";
  if (!(time_step_s > 0.0 && time_step_s <= 0.02)) err << "time_step_s must be in (0, 0.02]; ";
  if (solver_iterations < 1) err << "solver_iterations must be >= 1; ";
  positive(gravity_mps2, "gravity_mps2");
  positive(check_interval_s, "check_interval_s");
  positive(rest_speed_mps, "rest_speed_mps");
  positive(timeout_s, "timeout_s");
  return err.str();
}

SettleResult settleObjects(const Scene& scene, const std::vector<OrientedBox>& extra_static_boxes,
                           const SettleConfig& config, const ObjectCatalog& catalog) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("SettleConfig: " + e);
  const double body_friction = std::sqrt(config.static_friction);  // pairs multiply
  physics::BulletWorld world(config.gravity_mps2, config.solver_iterations);
  const physics::SceneBodies bodies = physics::addScene(
      world, scene, catalog, {config.collision_margin_m, config.tube_wall_segments}, body_friction);
  for (std::size_t i = 0; i < extra_static_boxes.size(); ++i) {
    physics::BodySpec spec;
    spec.shape =
        physics::makeBox(world, 0.5 * extra_static_boxes[i].size_m, config.collision_margin_m);
    spec.T_W_body = physics::toBt(extra_static_boxes[i].T_W_B);
    spec.friction = body_friction;
    spec.name = "extra box " + std::to_string(i);
    world.addBody(spec);
  }

  const auto stepsFor = [&](double duration_s) {
    return std::max(1, static_cast<int>(std::lround(duration_s / config.time_step_s)));
  };
  const int per_check = stepsFor(config.check_interval_s);
  const int max_steps = stepsFor(config.timeout_s);
  SettleResult out;
  while (!out.rested && world.steps() < max_steps) {
    for (int k = 0; k < per_check && world.steps() < max_steps; ++k) world.step(config.time_step_s);
    out.rested = std::all_of(bodies.objects.begin(), bodies.objects.end(),
                             [&](const btRigidBody* b) {
                               return b->getLinearVelocity().length() < config.rest_speed_mps;
                             });
  }
  out.sim_steps = world.steps();
  out.scene = scene;
  for (std::size_t i = 0; i < bodies.objects.size(); ++i) {
    const Eigen::Isometry3d T_W_O =
        physics::toEigen(bodies.objects[i]->getWorldTransform()) * bodies.T_C_O[i];
    ObjectPose& pose = out.scene.objects[i].pose;
    pose.position_m = T_W_O.translation();
    pose.orientation = Eigen::Quaterniond(T_W_O.linear()).normalized();
  }
  return out;
}

}  // namespace apm::sim
