#include "vgn_gemm.hpp"

#include <cstddef>

#include <Eigen/Core>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define APM_VGN_X86_KERNELS 1
#endif

#ifdef APM_VGN_OPENBLAS  // core/CMakeLists.txt: Debian's OpenMP build of OpenBLAS was found
#include <cblas.h>
#include <omp.h>
#endif

namespace apm::core::vgn {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void gemmEigen(const float* a, const float* w, float* y, int rows, int depth, int n) {
  const Eigen::Map<const RowMatrix> am(a, rows, depth);
  const Eigen::Map<const RowMatrix> wm(w, depth, n);
  Eigen::Map<RowMatrix> ym(y, rows, n);
  ym.noalias() = am * wm;
}

#ifdef APM_VGN_X86_KERNELS

// kRows rows x 16 columns per block: the accumulators stay in registers, a's values are
// broadcast, w's 16-float row segment is loaded once per depth step.
template <int kRows>
__attribute__((target("avx512f"))) inline void blockAvx512(const float* a, std::size_t depth,
                                                           const float* w, std::size_t n, float* y) {
  for (std::size_t n0 = 0; n0 < n; n0 += 16) {
    __m512 acc[kRows];
    for (int r = 0; r < kRows; ++r) acc[r] = _mm512_setzero_ps();
    const float* wp = w + n0;
    for (std::size_t k = 0; k < depth; ++k, wp += n) {
      const __m512 wv = _mm512_loadu_ps(wp);
      for (int r = 0; r < kRows; ++r)
        acc[r] = _mm512_fmadd_ps(_mm512_set1_ps(a[static_cast<std::size_t>(r) * depth + k]), wv, acc[r]);
    }
    for (int r = 0; r < kRows; ++r) _mm512_storeu_ps(y + static_cast<std::size_t>(r) * n + n0, acc[r]);
  }
}

__attribute__((target("avx512f"))) void gemmAvx512(const float* a, const float* w, float* y, int rows,
                                                   int depth, int n) {
  const auto d = static_cast<std::size_t>(depth), nn = static_cast<std::size_t>(n);
  int r = 0;
  for (; r + 8 <= rows; r += 8) blockAvx512<8>(a + r * d, d, w, nn, y + r * nn);
  for (; r < rows; ++r) blockAvx512<1>(a + r * d, d, w, nn, y + r * nn);
}

template <int kRows>
__attribute__((target("avx2,fma"))) inline void blockAvx2(const float* a, std::size_t depth,
                                                          const float* w, std::size_t n, float* y) {
  for (std::size_t n0 = 0; n0 < n; n0 += 16) {
    __m256 lo[kRows], hi[kRows];
    for (int r = 0; r < kRows; ++r) lo[r] = hi[r] = _mm256_setzero_ps();
    const float* wp = w + n0;
    for (std::size_t k = 0; k < depth; ++k, wp += n) {
      const __m256 w_lo = _mm256_loadu_ps(wp), w_hi = _mm256_loadu_ps(wp + 8);
      for (int r = 0; r < kRows; ++r) {
        const __m256 av = _mm256_set1_ps(a[static_cast<std::size_t>(r) * depth + k]);
        lo[r] = _mm256_fmadd_ps(av, w_lo, lo[r]);
        hi[r] = _mm256_fmadd_ps(av, w_hi, hi[r]);
      }
    }
    for (int r = 0; r < kRows; ++r) {
      _mm256_storeu_ps(y + static_cast<std::size_t>(r) * n + n0, lo[r]);
      _mm256_storeu_ps(y + static_cast<std::size_t>(r) * n + n0 + 8, hi[r]);
    }
  }
}

__attribute__((target("avx2,fma"))) void gemmAvx2(const float* a, const float* w, float* y, int rows,
                                                  int depth, int n) {
  const auto d = static_cast<std::size_t>(depth), nn = static_cast<std::size_t>(n);
  int r = 0;
  for (; r + 4 <= rows; r += 4) blockAvx2<4>(a + r * d, d, w, nn, y + r * nn);
  for (; r < rows; ++r) blockAvx2<1>(a + r * d, d, w, nn, y + r * nn);
}

#endif

#ifdef APM_VGN_OPENBLAS

// Which of Debian's OpenBLAS 0.3.21 builds, and why (each tried with sgemm called from several
// threads at once): the serial one is compiled without USE_LOCKING, so concurrent calls (our
// row-split threads, episodes in parallel) race on its buffer table and some return wrong
// products; the pthread one starts a thread per core as soon as it is loaded. The OpenMP one locks
// its buffers, starts no thread when loaded, and runs a call on the calling thread alone when that
// thread's OpenMP thread count is 1. That count belongs to the calling thread (an OpenMP ICV, not
// a global: openblas_set_num_threads(1) once would not hold for threads started later), so it is
// set for the call and then restored: no OpenMP thread is ever started, and callers share nothing.
void gemmBlas(const float* a, const float* w, float* y, int rows, int depth, int n) {
  const int caller_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, rows, n, depth, 1.0f, a, depth, w, n, 0.0f,
              y, n);
  omp_set_num_threads(caller_threads);
}

// The build loaded at run time is the one linked, unless a binary without its RUNPATH (installed)
// found another one through Debian's libopenblas.so.0 alternative: then Blas is not offered.
bool openblasIsOpenmpBuild() {
  static const bool openmp = openblas_get_parallel() == OPENBLAS_OPENMP;
  return openmp;
}

#endif

}  // namespace

// Not Blas: Debian's OpenBLAS 0.3.21 takes longer than our AVX-512 kernel for a forward pass on
// one thread (bench_vgn's BM_VgnForward; docs/vgn_detector.md, "Benchmarks").
GemmKernel bestGemmKernel() {
  for (const GemmKernel k : {GemmKernel::Avx512, GemmKernel::Avx2})
    if (vgnGemmKernelSupported(k)) return k;
  return GemmKernel::Eigen;
}

void gemm(GemmKernel kernel, const float* a, const float* w, float* y, int rows, int depth, int n) {
#ifdef APM_VGN_OPENBLAS
  if (kernel == GemmKernel::Blas) return gemmBlas(a, w, y, rows, depth, n);
#endif
#ifdef APM_VGN_X86_KERNELS
  if (n % 16 == 0 && kernel == GemmKernel::Avx512) return gemmAvx512(a, w, y, rows, depth, n);
  if (n % 16 == 0 && kernel == GemmKernel::Avx2) return gemmAvx2(a, w, y, rows, depth, n);
#endif
  gemmEigen(a, w, y, rows, depth, n);
}

}  // namespace apm::core::vgn

namespace apm::core {

const char* vgnGemmKernelName(VgnGemmKernel kernel) {
  switch (kernel) {
    case VgnGemmKernel::Avx512: return "avx512";
    case VgnGemmKernel::Avx2: return "avx2";
    case VgnGemmKernel::Blas: return "blas";
    case VgnGemmKernel::Best: return "best";
    case VgnGemmKernel::Eigen: break;
  }
  return "eigen";
}

bool vgnGemmKernelSupported(VgnGemmKernel kernel) {
#ifdef APM_VGN_OPENBLAS
  if (kernel == VgnGemmKernel::Blas) return vgn::openblasIsOpenmpBuild();
#else
  if (kernel == VgnGemmKernel::Blas) return false;
#endif
#ifdef APM_VGN_X86_KERNELS
  if (kernel == VgnGemmKernel::Avx512) return __builtin_cpu_supports("avx512f");
  if (kernel == VgnGemmKernel::Avx2) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  if (kernel == VgnGemmKernel::Avx512 || kernel == VgnGemmKernel::Avx2) return false;
#endif
  return true;
}

}  // namespace apm::core
