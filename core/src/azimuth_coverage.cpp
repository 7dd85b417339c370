#include "apm/core/azimuth_coverage.hpp"

#include <algorithm>

#include "apm/core/pose2.hpp"

namespace apm::core {

double AzimuthCoverage::add(double azimuth_rad) {
  if (!last_) {
    last_ = min_ = max_ = wrapAngle(azimuth_rad);
    return 0.0;
  }
  const double a = *last_ + wrapAngle(azimuth_rad - *last_);
  min_ = std::min(min_, a);
  max_ = std::max(max_, a);
  last_ = a;
  return max_ - min_;
}

}  // namespace apm::core
