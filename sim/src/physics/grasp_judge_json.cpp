#include "apm/sim/grasp_judge_json.hpp"

namespace apm::sim {

nlohmann::json toJson(const GraspJudgeConfig& c) {
  return {{"static_friction", c.static_friction},
          {"dynamic_friction", c.dynamic_friction},
          {"collision_margin_m", c.collision_margin_m},
          {"finger_force_n", c.finger_force_n},
          {"finger_mass_kg", c.finger_mass_kg},
          {"finger_close_speed_mps", c.finger_close_speed_mps},
          {"close_timeout_s", c.close_timeout_s},
          {"close_stall_speed_mps", c.close_stall_speed_mps},
          {"close_stall_time_s", c.close_stall_time_s},
          {"pre_grasp_offset_m", c.pre_grasp_offset_m},
          {"lift_m", c.lift_m},
          {"lift_speed_mps", c.lift_speed_mps},
          {"hold_duration_s", c.hold_duration_s},
          {"success_lift_fraction", c.success_lift_fraction},
          {"min_opening_fraction", c.min_opening_fraction},
          {"reference_min_opening_m", c.reference_min_opening_m},
          {"time_step_s", c.time_step_s},
          {"solver_iterations", c.solver_iterations},
          {"gravity_mps2", c.gravity_mps2},
          {"settle_duration_s", c.settle_duration_s},
          {"tube_wall_segments", c.tube_wall_segments}};
}

}  // namespace apm::sim
