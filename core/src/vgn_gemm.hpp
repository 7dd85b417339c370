#pragma once
// The matrix product under VGN's convolutions: y (rows x n) = a (rows x depth) * w (depth x n),
// all row-major. Hand-written AVX-512 and AVX2+FMA kernels, chosen at run time by what the CPU
// supports (the build itself targets plain x86-64, where Eigen would get SSE2 only), OpenBLAS's
// sgemm when built in, and Eigen's product as the portable fallback. Our kernels sum each output
// over depth in index order; OpenBLAS blocks depth its own way, but always the same way for a
// given shape. Every call on a given shape therefore gives the same bits, whichever thread makes
// it, and the network's chunks have fixed shapes: any thread count gives the same output.
#include "apm/core/vgn_network.hpp"

namespace apm::core::vgn {

using GemmKernel = VgnGemmKernel;

// The fastest kernel this CPU runs on one thread (Eigen when it lacks AVX2 and FMA); never Best,
// never Blas (slower: vgn_gemm.cpp).
[[nodiscard]] GemmKernel bestGemmKernel();

// Our SIMD kernels need n % 16 == 0 (every VGN layer has that); otherwise, or for Best, or for Blas
// when not built in, Eigen runs.
void gemm(GemmKernel kernel, const float* a, const float* w, float* y, int rows, int depth, int n);

}  // namespace apm::core::vgn
