#pragma once
// The draws VGN's generator makes with NumPy and SciPy, on our seeded core::Rng (private to
// apm_vgn_data).
#include <Eigen/Geometry>

#include "apm/core/random.hpp"

namespace apm::experiments::vgn {

// Poisson(lambda) by Knuth's product of uniforms (lambda is small here: VGN uses 4).
int poisson(core::Rng& rng, double lambda);

// A rotation uniform over SO(3) (Shoemake's subgroup algorithm, as scipy's Rotation.random).
Eigen::Quaterniond uniformRotation(core::Rng& rng);

}  // namespace apm::experiments::vgn
