#include "apm/robot/head_pointing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace apm::robot {

const char* toString(HeadPointingStatus status) {
  switch (status) {
    case HeadPointingStatus::Success: return "success";
    case HeadPointingStatus::OutOfRange: return "out of range";
    case HeadPointingStatus::TooClose: return "too close";
    case HeadPointingStatus::NotConverged: return "not converged";
  }
  return "?";
}

HeadPointingResult pointHead(const TiagoModel& model, const core::Pose2& base, double torso_m,
                             const Eigen::Vector3d& p_W, const HeadPointingConfig& config) {
  HeadPointingResult result;
  const auto& joints = model.headChain().joints();
  const double pan_lo = joints[1].lower, pan_hi = joints[1].upper;
  const double tilt_lo = joints[2].lower, tilt_hi = joints[2].upper;
  const Eigen::Vector3d p_B = base.toIsometry().inverse() * p_W;
  const auto& K = config.intrinsics;

  // Target in the optical frame and its pixel offset from the principal point.
  auto project = [&](double pan, double tilt, Eigen::Vector2d& r) -> double {
    const Eigen::Vector3d p_C = model.T_B_C(torso_m, pan, tilt).inverse() * p_B;
    r = {K.fx_px * p_C.x() / p_C.z(), K.fy_px * p_C.y() / p_C.z()};
    return p_C.z();
  };

  const Eigen::Vector3d p_cam0 = model.T_B_C(torso_m, 0.0, 0.0).translation();
  if ((p_B - p_cam0).norm() < config.min_distance_m) {
    result.status = HeadPointingStatus::TooClose;
    result.reason = "target closer than min_distance_m to the camera";
    return result;
  }
  // Initial guess: direction from the camera at rest, ignoring the axis offsets.
  const Eigen::Vector3d d = p_B - p_cam0;
  double pan = std::clamp(std::atan2(d.y(), d.x()), pan_lo, pan_hi);
  double tilt = std::clamp(std::atan2(d.z(), d.head<2>().norm()), tilt_lo, tilt_hi);

  Eigen::Vector2d r;
  for (int it = 0; it < config.max_iterations; ++it) {
    const double depth = project(pan, tilt, r);
    if (depth <= 0.0) break;  // behind the camera at the limits
    if (r.norm() < config.converged_px) break;
    constexpr double h = 1e-6;
    Eigen::Vector2d r_pan, r_tilt;
    project(pan + h, tilt, r_pan);
    project(pan, tilt + h, r_tilt);
    Eigen::Matrix2d J;
    J.col(0) = (r_pan - r) / h;
    J.col(1) = (r_tilt - r) / h;
    Eigen::Vector2d step = -J.colPivHouseholderQr().solve(r);
    if (!step.allFinite()) break;
    const double n = step.norm();
    if (n > 0.5) step *= 0.5 / n;  // stay in the basin when the first guess is far off
    pan = std::clamp(pan + step.x(), pan_lo, pan_hi);
    tilt = std::clamp(tilt + step.y(), tilt_lo, tilt_hi);
  }
  const double depth = project(pan, tilt, r);
  result.pan_rad = pan;
  result.tilt_rad = tilt;
  result.centre_error_px = depth > 0.0 ? r.norm() : INFINITY;
  if (depth > 0.0 && r.norm() <= config.success_tolerance_px) {
    result.status = HeadPointingStatus::Success;
    return result;
  }
  const bool at_limit = pan <= pan_lo + 1e-9 || pan >= pan_hi - 1e-9 || tilt <= tilt_lo + 1e-9 ||
                        tilt >= tilt_hi - 1e-9;
  std::ostringstream why;
  if (at_limit) {
    result.status = HeadPointingStatus::OutOfRange;
    why << "target needs head angles beyond the limits (clamped to pan " << pan << ", tilt "
        << tilt << " rad)";
  } else {
    result.status = HeadPointingStatus::NotConverged;
    why << "head pointing did not converge (centre error " << result.centre_error_px << " px)";
  }
  result.reason = why.str();
  return result;
}

}  // namespace apm::robot
