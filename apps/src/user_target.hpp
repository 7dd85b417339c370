#pragma once
// A user's pick in the world, a box they drew or a point they clicked, and the object it selects
// in a simulator scene: the episode backend makes that object the judged target, and the step
// renderer, drawing the episode again from its request, must select the same one.
#include <optional>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "apm/core/aabb.hpp"
#include "apm/sim/scene.hpp"
#include "apm/sim/scene_gen_config.hpp"

namespace apm::app {

inline constexpr double kPickRadiusM = 0.3;  // a pick a little off an object still selects it

// The object whose bounds hold the box's centre, else the one whose bounds' centre is nearest it
// in the plane within kPickRadiusM (a box drawn a little off); -1 for none.
[[nodiscard]] int objectPickedBy(const sim::Scene& scene, const core::Aabb& box_W);
// The object whose bounds hold the point, else the one whose bounds are nearest it within
// kPickRadiusM (a click on the table beside an object); -1 for none.
[[nodiscard]] int objectPickedBy(const sim::Scene& scene, const Eigen::Vector3d& point_W);

// The rough box the scene generator would give an object (its bounds grown by the margins in x,
// y and at the top, bottom kept), without the generator's random shift: the user said where it is.
[[nodiscard]] core::Aabb roughBoxAround(const sim::Scene& scene, int object,
                                        const sim::SceneGenConfig& gen);

struct PickedTarget {
  int object = -1;         // -1: the pick selects nothing
  core::Aabb rough_box_W;  // the box as given, or the one around the picked object
};

// A request's "target" as stored ({min_m, max_m} or {point_m}); throws std::invalid_argument
// naming the field for any other form.
[[nodiscard]] PickedTarget pickTarget(const sim::Scene& scene, const nlohmann::json& target,
                                      const sim::SceneGenConfig& gen);

}  // namespace apm::app
