#include "apm/sim/depth_noise.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace apm::sim {

void applyDepthNoise(core::DepthImage& depth, const DepthNoiseConfig& config, core::Rng& rng) {
  if (!config.enabled) return;  // no draws either: the rng stream is untouched
  const auto finite_nonneg = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!finite_nonneg(config.axial_base_m) || !finite_nonneg(config.axial_quadratic_per_m) ||
      !std::isfinite(config.axial_offset_m)) {
    throw std::invalid_argument("applyDepthNoise: sigma parameters must be finite and >= 0");
  }
  if (!(config.dropout_probability >= 0.0 && config.dropout_probability <= 1.0)) {
    throw std::invalid_argument("applyDepthNoise: dropout_probability must be in [0, 1]");
  }
  if (depth.depth_m.size() !=
      static_cast<std::size_t>(depth.width_px) * static_cast<std::size_t>(depth.height_px)) {
    throw std::invalid_argument("applyDepthNoise: depth_m size does not match width x height");
  }
  const bool dropout = config.dropout_probability > 0.0;
  // Row-major, one normal draw per valid pixel (plus one uniform draw first if dropout is on),
  // so the result depends on the seed and the set of valid pixels only.
  for (float& z : depth.depth_m) {
    if (!(z > 0.0f)) continue;  // no return stays no return
    if (dropout && rng.uniform01() < config.dropout_probability) {
      z = 0.0f;
      continue;
    }
    const double zd = static_cast<double>(z);
    const double dz = zd - config.axial_offset_m;
    const double sigma = config.axial_base_m + config.axial_quadratic_per_m * dz * dz;
    const double noisy = zd + rng.normal(0.0, sigma);
    z = noisy > 0.0 ? static_cast<float>(noisy) : 0.0f;
  }
}

}  // namespace apm::sim
