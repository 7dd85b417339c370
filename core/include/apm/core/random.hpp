#pragma once
// Seeded, platform-independent random numbers. Every random draw in the project goes through
// Rng so that the same seed gives the same episode bit for bit (std:: distributions differ
// between standard libraries; these do not).
#include <cstdint>

namespace apm::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t nextU64();
  // Uniform in [0, 1), 53 random bits.
  double uniform01();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [lo, hi] inclusive.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  // Standard normal by Box-Muller (no cached second value, so draws are easy to reason about).
  double normal(double mean = 0.0, double stddev = 1.0);
  // An independent stream derived from this one (for parallel or per-object draws).
  Rng fork();

 private:
  std::uint64_t s_[4];
};

}  // namespace apm::core
