#pragma once
// A point cloud with optional per-point normals (world frame unless the variable says otherwise).
#include <vector>

#include <Eigen/Core>

namespace apm::core {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // empty, or one unit normal per point

  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool hasNormals() const { return !normals.empty() && normals.size() == points.size(); }
};

}  // namespace apm::core
