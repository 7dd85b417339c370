#include "user_target.hpp"

#include <stdexcept>
#include <string>

namespace apm::app {
namespace {

Eigen::Vector3d point3(const nlohmann::json& target, const char* field) {
  const auto it = target.find(field);
  if (it == target.end() || !it->is_array() || it->size() != 3)
    throw std::invalid_argument(std::string("target.") + field + ": expected an array of 3 numbers");
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    if (!(*it)[static_cast<std::size_t>(i)].is_number())
      throw std::invalid_argument(std::string("target.") + field + ": expected an array of 3 numbers");
    p[i] = (*it)[static_cast<std::size_t>(i)].get<double>();
  }
  return p;
}

}  // namespace

int objectPickedBy(const sim::Scene& scene, const core::Aabb& box_W) {
  const Eigen::Vector3d c = box_W.center();
  int best = -1;
  double best_d = kPickRadiusM;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::Aabb b = sim::objectWorldAabb(scene, i);
    if (b.contains(c)) return static_cast<int>(i);
    const double d = (b.center().head<2>() - c.head<2>()).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int objectPickedBy(const sim::Scene& scene, const Eigen::Vector3d& point_W) {
  int best = -1;
  double best_d = kPickRadiusM;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const core::Aabb b = sim::objectWorldAabb(scene, i);
    const Eigen::Vector3d gap = (b.min_m - point_W).cwiseMax(point_W - b.max_m).cwiseMax(0.0);
    const double d = gap.norm();
    if (d == 0.0) return static_cast<int>(i);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

core::Aabb roughBoxAround(const sim::Scene& scene, int object, const sim::SceneGenConfig& gen) {
  const core::Aabb b = sim::objectWorldAabb(scene, static_cast<std::size_t>(object));
  const double mxy = gen.rough_target_margin_xy_m;
  return {b.min_m - Eigen::Vector3d(mxy, mxy, 0.0),
          b.max_m + Eigen::Vector3d(mxy, mxy, gen.rough_target_margin_top_m)};
}

PickedTarget pickTarget(const sim::Scene& scene, const nlohmann::json& target,
                        const sim::SceneGenConfig& gen) {
  if (!target.is_object()) throw std::invalid_argument("target: expected an object");
  if (target.contains("point_m")) {
    const int object = objectPickedBy(scene, point3(target, "point_m"));
    return {object, object < 0 ? core::Aabb{} : roughBoxAround(scene, object, gen)};
  }
  const core::Aabb box{point3(target, "min_m"), point3(target, "max_m")};
  return {objectPickedBy(scene, box), box};
}

}  // namespace apm::app
