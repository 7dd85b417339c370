#include "apm/experiments/judge_config_json.hpp"

#include "apm/io/json_field_reader.hpp"
#include "episode_config_json.hpp"
#include "sim_robot.hpp"

namespace apm::experiments {

nlohmann::json judgeConfigJson() { return toJson(SimRobotConfig{}.grasp.judge); }

void fromJson(const nlohmann::json& j, sim::GraspJudgeConfig& out, const std::string& context) {
  sim::GraspJudgeConfig c = out;
  io::FieldReader r(j, context);
  r.number("static_friction", c.static_friction);
  r.number("dynamic_friction", c.dynamic_friction);
  r.number("collision_margin_m", c.collision_margin_m);
  r.number("finger_force_n", c.finger_force_n);
  r.number("finger_mass_kg", c.finger_mass_kg);
  r.number("finger_close_speed_mps", c.finger_close_speed_mps);
  r.number("close_timeout_s", c.close_timeout_s);
  r.number("close_stall_speed_mps", c.close_stall_speed_mps);
  r.number("close_stall_time_s", c.close_stall_time_s);
  r.number("pre_grasp_offset_m", c.pre_grasp_offset_m);
  r.number("lift_m", c.lift_m);
  r.number("lift_speed_mps", c.lift_speed_mps);
  r.number("hold_duration_s", c.hold_duration_s);
  r.number("success_lift_fraction", c.success_lift_fraction);
  r.number("min_opening_fraction", c.min_opening_fraction);
  r.number("reference_min_opening_m", c.reference_min_opening_m);
  r.number("time_step_s", c.time_step_s);
  r.integer("solver_iterations", c.solver_iterations);
  r.number("gravity_mps2", c.gravity_mps2);
  r.number("settle_duration_s", c.settle_duration_s);
  r.integer("tube_wall_segments", c.tube_wall_segments);
  r.finish();
  r.validateFields(c.validate());
  out = c;
}

}  // namespace apm::experiments
