#include "apm/robot/reachability_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace apm::robot {
namespace {
constexpr double kPi = std::numbers::pi;

int angleBin(double angle, double lo, double hi, int bins, bool wraps) {
  const int b = static_cast<int>(std::floor((angle - lo) / (hi - lo) * bins));
  if (wraps) return ((b % bins) + bins) % bins;
  return std::clamp(b, 0, bins - 1);  // pitch = +-pi/2 exactly belongs to the end bins
}
}  // namespace

ReachabilityGridSpec ReachabilityGridSpec::forArm(Arm arm) {
  ReachabilityGridSpec spec;
  if (arm == Arm::Right) {
    const double y_max = spec.min_m.y() + spec.position_bins[1] * spec.position_resolution_m;
    spec.min_m.y() = -y_max;
  }
  return spec;
}

std::uint32_t ReachabilityGridSpec::voxelCount() const {
  return static_cast<std::uint32_t>(position_bins[0] * position_bins[1] * position_bins[2]);
}
std::uint32_t ReachabilityGridSpec::orientationCount() const {
  return static_cast<std::uint32_t>(angle_bins[0] * angle_bins[1] * angle_bins[2]);
}

std::string ReachabilityGridSpec::validate() const {
  std::ostringstream err;
  if (!(position_resolution_m > 0.0)) err << "position_resolution_m must be positive; ";
  if (!min_m.allFinite()) err << "min_m must be finite; ";
  for (int b : position_bins)
    if (b < 1 || b > 1024) err << "position_bins must be in [1, 1024]; ";
  for (int b : angle_bins)
    if (b < 1 || b > 64) err << "angle_bins must be in [1, 64]; ";
  if (err.str().empty() && static_cast<double>(voxelCount()) * orientationCount() > 4.0e9)
    err << "grid too large for 32-bit cell keys; ";
  return err.str();
}

Eigen::Vector3d eulerXyzFromRotation(const Eigen::Matrix3d& R) {
  // R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = -sin a cos b, R22 = cos a cos b,
  // R01 = -cos b sin c, R00 = cos b cos c.
  const double pitch = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  double roll, yaw;
  if (std::abs(R(0, 2)) < 1.0 - 1e-12) {
    roll = std::atan2(-R(1, 2), R(2, 2));
    yaw = std::atan2(-R(0, 1), R(0, 0));
  } else {  // gimbal lock: only roll +- yaw is defined; put it all in roll
    roll = std::atan2(R(2, 1), R(1, 1));
    yaw = 0.0;
  }
  return {roll, pitch, yaw};
}

Eigen::Matrix3d rotationFromEulerXyz(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

bool ReachabilityGridSpec::locate(const Eigen::Isometry3d& T_B_G, std::uint32_t& voxel,
                                  std::uint32_t& orientation) const {
  const Eigen::Vector3d rel = (T_B_G.translation() - min_m) / position_resolution_m;
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(rel[a]);
    if (!(f >= 0.0 && f < position_bins[static_cast<std::size_t>(a)])) return false;
    idx[a] = static_cast<int>(f);
  }
  voxel = static_cast<std::uint32_t>((idx[0] * position_bins[1] + idx[1]) * position_bins[2] + idx[2]);
  const Eigen::Vector3d e = eulerXyzFromRotation(T_B_G.linear());
  const int ir = angleBin(e.x(), -kPi, kPi, angle_bins[0], true);
  const int ip = angleBin(e.y(), -kPi / 2, kPi / 2, angle_bins[1], false);
  const int iy = angleBin(e.z(), -kPi, kPi, angle_bins[2], true);
  orientation = static_cast<std::uint32_t>((ir * angle_bins[1] + ip) * angle_bins[2] + iy);
  return true;
}

Eigen::Vector3d ReachabilityGridSpec::voxelCentre(std::uint32_t voxel) const {
  const int nz = position_bins[2], ny = position_bins[1];
  const int v = static_cast<int>(voxel);
  const int iz = v % nz, iy = (v / nz) % ny, ix = v / (nz * ny);
  return min_m + position_resolution_m * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
}

Eigen::Isometry3d ReachabilityGridSpec::cellCentre(std::uint32_t voxel,
                                                   std::uint32_t orientation) const {
  const int o = static_cast<int>(orientation);
  const int iy = o % angle_bins[2], ip = (o / angle_bins[2]) % angle_bins[1];
  const int ir = o / (angle_bins[2] * angle_bins[1]);
  const Eigen::Vector3d rpy(-kPi + (ir + 0.5) * 2 * kPi / angle_bins[0],
                            -kPi / 2 + (ip + 0.5) * kPi / angle_bins[1],
                            -kPi + (iy + 0.5) * 2 * kPi / angle_bins[2]);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromEulerXyz(rpy);
  T.translation() = voxelCentre(voxel);
  return T;
}

}  // namespace apm::robot
