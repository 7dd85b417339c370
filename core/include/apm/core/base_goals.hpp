#pragma once
// Candidate base goals (paper II-A): N_b base poses on a circle around the rough target position,
// each facing the target, checked against the observed navigation grid with the robot's
// footprint. Reference: 18 goals at 20 deg steps, radius 1.0 m while exploring and 0.75 m in grasp
// mode; a goal is kept if its cell and at least one diagonal neighbour are free in the inflated
// grid.
//
// A cell is checked as GridAStar treats it (so a feasible goal is never GoalBlocked there, given
// footprint_radius_m equal to GridAStarConfig::inflation_radius_m): Occupied if an Occupied cell's
// centre lies within footprint_radius_m of its centre (OccupancyGrid::inflated's rule), else
// Unknown if the cell is Unknown and unknown cells do not count as free, else free.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apm/core/occupancy_grid.hpp"
#include "apm/core/pose2.hpp"

namespace apm::core {

enum class GoalMode : std::uint8_t {
  Explore,  // gather information from afar
  Grasp,    // closer, once a stable grasp exists and the covered azimuth is >= pi/4
};

enum class GoalStatus : std::uint8_t {
  Feasible,
  Occupied,    // within the footprint of an observed obstacle (or no diagonal neighbour free)
  Unknown,     // unobserved, and treat_unknown_as_free is false
  OutsideMap,  // the goal cell lies outside the grid
};
[[nodiscard]] const char* toString(GoalStatus status);

struct BaseGoalConfig {
  int num_goals = 18;                // N_b; 360 / 18 = 20 deg steps
  double explore_radius_m = 1.0;
  double grasp_radius_m = 0.75;
  double first_azimuth_rad = 0.0;    // goal 0 lies at target + radius * (cos, sin)(this)
  double footprint_radius_m = 0.32;  // TIAGo++ base radius 0.27 m + 0.05 m margin
  // The reference rasterises only known obstacles, so unobserved cells are free for goals.
  bool treat_unknown_as_free = true;
  // Reference rule: besides the goal cell, at least one of its four diagonal neighbours must be
  // free (a goal squeezed into a one-cell pocket of the inflated grid is dropped).
  bool require_free_diagonal_neighbour = true;

  [[nodiscard]] double radius_m(GoalMode mode) const {
    return mode == GoalMode::Grasp ? grasp_radius_m : explore_radius_m;
  }
  [[nodiscard]] std::string validate() const;  // empty if valid, else the offending fields
  bool operator==(const BaseGoalConfig&) const = default;
};

struct BaseGoal {
  int index = 0;              // 0 .. num_goals - 1, counter-clockwise from first_azimuth_rad
  double azimuth_rad = 0.0;   // direction from the target to the goal, in (-pi, pi]
  Pose2 pose_W;               // on the circle, yaw facing the target
  Eigen::Vector2i cell = Eigen::Vector2i::Zero();  // grid cell of the position (may be outside)
  GoalStatus status = GoalStatus::Feasible;
  [[nodiscard]] bool feasible() const { return status == GoalStatus::Feasible; }
};

// All num_goals goals around target_W (its z is ignored), each with its status against the
// observed (not inflated) grid. Throws std::invalid_argument if config.validate() fails.
[[nodiscard]] std::vector<BaseGoal> sampleBaseGoals(const Eigen::Vector2d& target_W, GoalMode mode,
                                                    const OccupancyGrid& observed,
                                                    const BaseGoalConfig& config = BaseGoalConfig{});

// The status of a base placed at the centre of `cell` (without the diagonal-neighbour rule).
[[nodiscard]] GoalStatus footprintStatus(const OccupancyGrid& observed, const Eigen::Vector2i& cell,
                                         double footprint_radius_m, bool treat_unknown_as_free);

}  // namespace apm::core
