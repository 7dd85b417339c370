#pragma once
// Optional depth-sensor noise (off by default, as in the reference simulation).
#include "apm/core/camera.hpp"
#include "apm/core/random.hpp"

namespace apm::sim {

struct DepthNoiseConfig {
  bool enabled = false;
  // Axial noise sigma(z) = axial_base_m + axial_quadratic_per_m * (z - axial_offset_m)^2,
  // the structured-light model of Nguyen et al. (2012) for Kinect-class sensors.
  double axial_base_m = 0.0012;
  double axial_quadratic_per_m = 0.0019;
  double axial_offset_m = 0.4;
  // Probability that a valid pixel drops out (reads 0).
  double dropout_probability = 0.0;
};

// Perturbs valid pixels in place; draws come from rng only, so a seed fixes the result.
void applyDepthNoise(core::DepthImage& depth, const DepthNoiseConfig& config, core::Rng& rng);

}  // namespace apm::sim
