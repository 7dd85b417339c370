#pragma once
// The azimuth range around the target covered by the views so far (reference
// calculate_theta_coverage): azimuths are unwrapped step to step (the smaller turn is assumed),
// coverage = max - min of the unwrapped azimuths. Grasp mode needs coverage >= pi/4.
#include <optional>

namespace apm::core {

class AzimuthCoverage {
 public:
  // Adds the azimuth (rad, any branch) of this step's view; returns the coverage.
  double add(double azimuth_rad);
  void reset() { last_.reset(); }
  [[nodiscard]] double coverage_rad() const { return last_ ? max_ - min_ : 0.0; }
  // The unwrapped azimuth of the last view.
  [[nodiscard]] double last_rad() const { return last_.value_or(0.0); }

 private:
  std::optional<double> last_;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace apm::core
