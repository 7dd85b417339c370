#include "apm/core/gripper_model.hpp"

#include <cmath>
#include <sstream>

namespace apm::core {

std::string GripperModel::validate() const {
  std::ostringstream err;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) err << name << " must be positive; ";
  };
  positive(max_opening_m, "max_opening_m");
  positive(finger_depth_m, "finger_depth_m");
  positive(finger_thickness_m, "finger_thickness_m");
  positive(finger_width_m, "finger_width_m");
  positive(palm_depth_m, "palm_depth_m");
  positive(palm_width_m, "palm_width_m");
  if (!(fingertip_past_centre_m > 0.0 && fingertip_past_centre_m < finger_depth_m))
    err << "fingertip_past_centre_m must be in (0, finger_depth_m); ";
  if (!(min_finger_clearance_m >= 0.0) || !(maxWidth_m() > 0.0))
    err << "min_finger_clearance_m must be in [0, max_opening_m / 2); ";
  return err.str();
}

std::array<OrientedBox, 3> gripperBoxes(const Eigen::Isometry3d& T_W_G, const GripperModel& g) {
  const double half_open = 0.5 * g.max_opening_m;
  const auto box = [&](const Eigen::Vector3d& centre_G, const Eigen::Vector3d& half) {
    OrientedBox b;
    b.T_W_B = T_W_G * Eigen::Translation3d(centre_G);
    b.half_extents_m = half;
    return b;
  };
  const Eigen::Vector3d finger_half(0.5 * g.finger_width_m, 0.5 * g.finger_thickness_m,
                                    0.5 * g.finger_depth_m);
  const double finger_y = half_open + 0.5 * g.finger_thickness_m;
  const double finger_z = g.fingertip_past_centre_m - 0.5 * g.finger_depth_m;
  const double palm_z = g.fingertip_past_centre_m - g.finger_depth_m - 0.5 * g.palm_depth_m;
  return {box({0.0, -finger_y, finger_z}, finger_half), box({0.0, finger_y, finger_z}, finger_half),
          box({0.0, 0.0, palm_z},
              {0.5 * g.palm_width_m, half_open + g.finger_thickness_m, 0.5 * g.palm_depth_m})};
}

}  // namespace apm::core
