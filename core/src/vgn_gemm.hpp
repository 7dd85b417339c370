#pragma once
// The matrix product under VGN's convolutions: y (rows x n) = a (rows x depth) * w (depth x n),
// all row-major. Hand-written AVX-512 and AVX2+FMA kernels, chosen at run time by what the CPU
// supports (the build itself targets plain x86-64, where Eigen would get SSE2 only), and Eigen's
// product as the portable fallback. Each output is one sum over depth in index order, so a given
// kernel gives the same bits whatever the row blocking or thread count.
#include "apm/core/vgn_network.hpp"

namespace apm::core::vgn {

using GemmKernel = VgnGemmKernel;

// The fastest kernel this CPU runs (Eigen when it lacks AVX2 and FMA); never Best.
[[nodiscard]] GemmKernel bestGemmKernel();

// The SIMD kernels need n % 16 == 0 (every VGN layer has that); otherwise, or for Best, Eigen runs.
void gemm(GemmKernel kernel, const float* a, const float* w, float* y, int rows, int depth, int n);

}  // namespace apm::core::vgn
