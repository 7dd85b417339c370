#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "apm/experiments/statistics.hpp"

namespace apm::experiments {
namespace {

// Hand values: p = k/n, centre = (p + z^2/2n) / (1 + z^2/n),
// half = z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/4n^2), z = 1.959964.
TEST(WilsonInterval, HandValues) {
  const Interval none = wilsonInterval(0, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775328, 1e-7);  // z^2/n / (1 + z^2/n)
  const Interval half = wilsonInterval(5, 10);
  EXPECT_NEAR(half.lo, 0.2365931, 1e-7);
  EXPECT_NEAR(half.hi, 0.7634069, 1e-7);
  EXPECT_NEAR(half.lo + half.hi, 1.0, 1e-12);  // symmetric about 1/2
  const Interval all = wilsonInterval(10, 10);
  EXPECT_NEAR(all.lo, 0.7224672, 1e-7);
  EXPECT_EQ(all.hi, 1.0);
  const Interval two = wilsonInterval(2, 10);
  EXPECT_NEAR(two.lo, 0.0566822, 1e-7);
  EXPECT_NEAR(two.hi, 0.5098375, 1e-7);
  const Interval one = wilsonInterval(1, 1);
  EXPECT_NEAR(one.lo, 0.2065493, 1e-7);
  EXPECT_EQ(one.hi, 1.0);
}

TEST(WilsonInterval, NarrowsWithNAndHandlesEdges) {
  const Interval small = wilsonInterval(46, 50);
  const Interval large = wilsonInterval(460, 500);  // the paper's episode count
  EXPECT_LT(large.hi - large.lo, small.hi - small.lo);
  EXPECT_LT(large.lo, 0.92);
  EXPECT_GT(large.hi, 0.92);
  const Interval empty = wilsonInterval(0, 0);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 1.0);
  EXPECT_THROW((void)wilsonInterval(3, 2), std::invalid_argument);
}

TEST(MeanStd, SampleStandardDeviation) {
  const MeanStd m = meanStd({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_NEAR(m.std, std::sqrt(32.0 / 7.0), 1e-12);  // n - 1, not n (that would be 2)
  // A large offset does not eat the variance.
  const MeanStd offset = meanStd({1e9 + 1.0, 1e9 + 2.0, 1e9 + 3.0});
  EXPECT_NEAR(offset.std, 1.0, 1e-6);
  const MeanStd single = meanStd({3.5});
  EXPECT_EQ(single.mean, 3.5);
  EXPECT_TRUE(std::isnan(single.std));
  EXPECT_TRUE(std::isnan(meanStd({}).mean));
}

}  // namespace
}  // namespace apm::experiments
