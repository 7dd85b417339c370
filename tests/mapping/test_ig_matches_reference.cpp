// The optimised rear-side IG (clipped rays, batched directions) against the per-ray reference
// transcribed from the sampling rule (tests/reference/reference_ig.hpp): identical counts, view by
// view, on the reference's 36 candidates, random views around the box and views from inside or
// next to the grid. The rule counts voxels, so the tolerance is zero.
#include <gtest/gtest.h>

#include "apm/core/information_gain.hpp"
#include "ig_fixture.hpp"
#include "reference_ig.hpp"

namespace apm::reference {
namespace {

void expectIdenticalCounts(const IgFixture& f, const std::vector<Eigen::Isometry3d>& views,
                           int threads, const char* set) {
  const core::RearSideInformationGain ig(f.volume, f.rough);
  const auto ours = ig.gains(views, f.intrinsics, threads);
  ASSERT_EQ(ours.size(), views.size());
  int with_gain = 0;
  for (std::size_t n = 0; n < views.size(); ++n) {
    EXPECT_EQ(ours[n], referenceRearSideIg(f.volume, f.rough, views[n], f.intrinsics))
        << set << " view " << n << ", " << threads << " thread(s)";
    with_gain += ours[n] > 0;
  }
  // The check means something only if the frame leaves gain to count.
  EXPECT_GT(with_gain, static_cast<int>(views.size()) / 4) << set;
}

const IgFixture& fixture() {
  static const IgFixture f = makeIgFixture();
  return f;
}

TEST(IgMatchesReference, CandidateViews) {
  ASSERT_EQ(fixture().error, "");
  ASSERT_EQ(fixture().views.size(), 36U);
  expectIdenticalCounts(fixture(), fixture().views, 1, "candidate");
  expectIdenticalCounts(fixture(), fixture().views, 2, "candidate");
}

TEST(IgMatchesReference, RandomViewsAroundTheBox) {
  ASSERT_EQ(fixture().error, "");
  core::Rng rng(7);
  expectIdenticalCounts(fixture(), randomViewsAround(fixture().rough, 200, rng), 1, "random");
}

TEST(IgMatchesReference, ViewsFromInsideOrNextToTheGrid) {
  ASSERT_EQ(fixture().error, "");
  core::Rng rng(11);
  const auto views = viewsNearTheGrid(fixture().rough, 150, rng);
  const core::RearSideInformationGain ig(fixture().volume, fixture().rough);
  const auto ours = ig.gains(views, fixture().intrinsics, 1);
  for (std::size_t n = 0; n < views.size(); ++n)
    EXPECT_EQ(ours[n], referenceRearSideIg(fixture().volume, fixture().rough, views[n],
                                           fixture().intrinsics))
        << "near view " << n;
}

}  // namespace
}  // namespace apm::reference
