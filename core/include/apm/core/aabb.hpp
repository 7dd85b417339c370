#pragma once
// Axis-aligned box in some frame (world unless the variable name says otherwise).
#include <Eigen/Core>

namespace apm::core {

struct Aabb {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();

  [[nodiscard]] Eigen::Vector3d center() const { return 0.5 * (min_m + max_m); }
  [[nodiscard]] Eigen::Vector3d size() const { return max_m - min_m; }
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  // Grown by margin on each side (per axis).
  [[nodiscard]] Aabb inflated(const Eigen::Vector3d& margin_m) const {
    return {min_m - margin_m, max_m + margin_m};
  }
  void extend(const Eigen::Vector3d& p) {
    min_m = min_m.cwiseMin(p);
    max_m = max_m.cwiseMax(p);
  }
  bool operator==(const Aabb&) const = default;
};

}  // namespace apm::core
