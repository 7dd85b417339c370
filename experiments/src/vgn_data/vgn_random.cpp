#include "vgn_random.hpp"

#include <cmath>
#include <numbers>

namespace apm::experiments::vgn {

int poisson(core::Rng& rng, double lambda) {
  const double limit = std::exp(-lambda);
  int k = 0;
  for (double product = rng.uniform01(); product > limit; product *= rng.uniform01()) ++k;
  return k;
}

Eigen::Quaterniond uniformRotation(core::Rng& rng) {
  const double u1 = rng.uniform01();
  const double u2 = 2.0 * std::numbers::pi * rng.uniform01();
  const double u3 = 2.0 * std::numbers::pi * rng.uniform01();
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3))
      .normalized();
}

}  // namespace apm::experiments::vgn
