#pragma once
// The statistics of the reports: rate intervals and mean ± sample standard deviation.
#include <cstddef>
#include <vector>

namespace apm::experiments {

// 97.5% quantile of the standard normal: the two-sided 95% interval.
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};

// Wilson score interval of a binomial proportion k/n (as fractions). Unlike the normal
// approximation it stays inside [0, 1] and is not empty at 0/n or n/n, which are common here
// (e.g. GFR 0.0% for Breyer). n == 0 gives [0, 1]. Throws std::invalid_argument if k > n.
[[nodiscard]] Interval wilsonInterval(std::size_t k, std::size_t n, double z = kZ95);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample (n - 1); NaN for fewer than 2 values
};
// NaN mean for no values. Two passes, so large offsets do not eat the variance.
[[nodiscard]] MeanStd meanStd(const std::vector<double>& values);

}  // namespace apm::experiments
