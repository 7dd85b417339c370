#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <sstream>
#include <stdexcept>

#include "apm/experiments/sweep.hpp"
#include "synthetic_episode.hpp"
#include "temp_dir.hpp"

namespace apm::experiments {
namespace {

using test::syntheticEpisode;
using test::TempDir;

SweepGrid smallGrid(std::uint64_t seeds = 20) {
  SweepGrid g;
  g.policies = {"naive", "actpermoma"};
  g.scene_kinds = {sim::SceneKind::Simple, sim::SceneKind::Complex};
  g.seed_start = 100;
  g.seeds = seeds;
  PolicyOverrides q7;
  q7.quality_threshold = 0.7;
  g.override_sets = {PolicyOverrides{}, q7};
  return g;
}

TEST(SweepPlan, ProductInSeedMajorOrder) {
  const SweepPlan plan = SweepPlan::fromGrid(smallGrid(3));
  ASSERT_EQ(plan.size(), 2U * 2U * 2U * 3U);
  // The first 8 specs are seed 100 of every (scene, policy, overrides); then seed 101.
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(plan.specs[i].seed, 100U);
  EXPECT_EQ(plan.specs[8].seed, 101U);
  EXPECT_EQ(cellLabel(plan.specs[0]), "naive");
  EXPECT_EQ(cellLabel(plan.specs[1]), "naive q=0.7");
  EXPECT_EQ(cellLabel(plan.specs[2]), "actpermoma");
  EXPECT_EQ(plan.specs[4].scene_kind, sim::SceneKind::Complex);
  EXPECT_EQ(plan.specs.back().seed, 102U);
  std::set<std::tuple<std::string, sim::SceneKind, std::uint64_t>> keys;
  for (const auto& s : plan.specs) keys.insert({cellLabel(s), s.scene_kind, s.seed});
  EXPECT_EQ(keys.size(), plan.size());
}

TEST(SweepPlan, PresetsAreADimensionOfTheirOwn) {
  SweepGrid g = smallGrid(1);
  g.presets = {Preset::Reference, Preset::Robot, Preset::Robot};
  const SweepPlan plan = SweepPlan::fromGrid(g);
  ASSERT_EQ(plan.size(), 2U * 2U * 2U * 2U);
  std::set<std::string> labels;
  for (const auto& s : plan.specs) labels.insert(cellLabel(s));
  EXPECT_TRUE(labels.count("actpermoma robot"));
  EXPECT_TRUE(labels.count("naive q=0.7 robot"));
  EXPECT_TRUE(labels.count("naive"));
  g.presets.clear();
  EXPECT_EQ(g.validate(), "no presets");
}

TEST(SweepPlan, DuplicatesDroppedAndBadGridsRejected) {
  SweepGrid g = smallGrid(2);
  g.override_sets.push_back(g.override_sets[1]);
  g.policies.push_back("naive");
  EXPECT_EQ(SweepPlan::fromGrid(g).size(), 16U);
  EXPECT_EQ(SweepPlan::fromGrid(g).fingerprint(), SweepPlan::fromGrid(smallGrid(2)).fingerprint());
  EXPECT_NE(SweepPlan::fromGrid(smallGrid(3)).fingerprint(), SweepPlan::fromGrid(smallGrid(2)).fingerprint());

  SweepGrid bad = smallGrid();
  bad.seeds = 0;
  EXPECT_THROW((void)SweepPlan::fromGrid(bad), std::invalid_argument);
  bad = smallGrid();
  bad.policies = {"vgn"};
  EXPECT_NE(bad.validate().find("vgn"), std::string::npos);
  bad = smallGrid();
  bad.scene_kinds.clear();
  EXPECT_NE(bad.validate(), "");
  bad = smallGrid();
  bad.seed_start = std::numeric_limits<std::uint64_t>::max();
  bad.seeds = 2;
  EXPECT_NE(bad.validate().find("overflow"), std::string::npos);
  bad.seeds = 1;  // exactly the last seed fits
  EXPECT_EQ(bad.validate(), "");
}

TEST(Sweep, RunsEverySpecOnceAndStoresIt) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  const SweepPlan plan = SweepPlan::fromGrid(smallGrid(5));
  SweepOptions opt;
  opt.threads = 2;
  std::size_t progress_calls = 0;
  opt.on_progress = [&](const SweepProgress& p) {
    ++progress_calls;
    EXPECT_EQ(p.planned, plan.size());
  };
  const SweepSummary s = runSweep(plan, store, [](const EpisodeSpec& sp) { return syntheticEpisode(sp); }, opt);
  EXPECT_EQ(s.done, plan.size());
  EXPECT_EQ(s.skipped, 0U);
  EXPECT_EQ(s.failed, 0U);
  EXPECT_FALSE(s.stopped);
  EXPECT_EQ(progress_calls, plan.size());
  EXPECT_EQ(store.size(), plan.size());
  ResultFilter f;
  f.sweep_key = plan.fingerprint();  // the default key
  EXPECT_EQ(store.query(f).size(), plan.size());
  // Everything is there now: a second run only skips.
  const SweepSummary again = runSweep(plan, store, [](const EpisodeSpec&) -> EpisodeResult {
    throw std::logic_error("must not run");
  });
  EXPECT_EQ(again.skipped, plan.size());
  EXPECT_EQ(again.done + again.failed, 0U);
}

TEST(Sweep, StoppedMidwayThenResumedEqualsAnUninterruptedSingleThreadRun) {
  const TempDir dir;
  const SweepPlan plan = SweepPlan::fromGrid(smallGrid(20));  // 160 episodes

  ResultStore reference(dir / "reference.db");
  SweepOptions one;
  one.threads = 1;
  ASSERT_EQ(runSweep(plan, reference, [](const EpisodeSpec& s) { return syntheticEpisode(s); }, one).done,
            plan.size());

  ResultStore store(dir / "resumed.db");
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  constexpr int kStopAfter = 25;
  const EpisodeFunction stopping = [&](const EpisodeSpec& s) {
    if (++calls == kStopAfter) stop = true;  // as a Ctrl-C during the 25th episode
    return syntheticEpisode(s);
  };
  SweepOptions two;
  two.threads = 2;
  two.stop = &stop;
  const SweepSummary first = runSweep(plan, store, stopping, two);
  EXPECT_TRUE(first.stopped);
  // The 25th finishes, so does the one the other worker may have started; nothing after.
  EXPECT_GE(first.done, static_cast<std::size_t>(kStopAfter));
  EXPECT_LE(first.done, static_cast<std::size_t>(kStopAfter) + 1);
  EXPECT_EQ(first.done + first.not_started, plan.size());
  EXPECT_EQ(store.size(), first.done);  // every finished one is kept

  stop = false;
  const SweepSummary second = runSweep(plan, store, [](const EpisodeSpec& s) { return syntheticEpisode(s); }, two);
  EXPECT_FALSE(second.stopped);
  EXPECT_EQ(second.skipped, first.done);
  EXPECT_EQ(second.done, plan.size() - first.done);
  EXPECT_EQ(store.all(), reference.all());
}

TEST(Sweep, AThrowingEpisodeIsCountedAndTheRestComplete) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  const SweepPlan plan = SweepPlan::fromGrid(smallGrid(10));
  const auto throws = [](const EpisodeSpec& s) { return s.seed % 5 == 3; };
  std::size_t expected_failures = 0;
  for (const auto& s : plan.specs) expected_failures += throws(s) ? 1 : 0;
  ASSERT_GT(expected_failures, 0U);
  SweepOptions opt;
  opt.threads = 2;
  const SweepSummary s = runSweep(plan, store, [&](const EpisodeSpec& sp) {
    if (throws(sp)) throw std::runtime_error("IK solver exploded at seed " + std::to_string(sp.seed));
    return syntheticEpisode(sp);
  }, opt);
  EXPECT_EQ(s.failed, expected_failures);
  EXPECT_EQ(s.done, plan.size() - expected_failures);
  ASSERT_EQ(s.failures.size(), expected_failures);
  for (const SweepFailure& f : s.failures) {
    EXPECT_TRUE(throws(f.spec));
    EXPECT_NE(f.error.find("IK solver exploded at seed " + std::to_string(f.spec.seed)), std::string::npos);
    EXPECT_FALSE(store.contains(f.spec));  // not stored as an outcome: the next run retries it
  }
  // Failures come in plan order.
  for (std::size_t i = 1; i < s.failures.size(); ++i)
    EXPECT_LE(s.failures[i - 1].spec.seed, s.failures[i].spec.seed);
  const SweepSummary retry = runSweep(plan, store, [](const EpisodeSpec& sp) { return syntheticEpisode(sp); }, opt);
  EXPECT_EQ(retry.done, expected_failures);
  EXPECT_EQ(store.size(), plan.size());
}

TEST(Sweep, ResultsForAnotherSpecOrInvalidResultsAreFailures) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  const SweepPlan plan = SweepPlan::fromGrid(smallGrid(2));
  const SweepSummary s = runSweep(plan, store, [](const EpisodeSpec& sp) {
    EpisodeResult r = syntheticEpisode(sp, false);
    if (sp.seed == 100) r.spec.seed = 5;
    if (sp.seed == 101) r.wall_s = -1.0;
    return r;
  });
  EXPECT_EQ(s.failed, plan.size());
  EXPECT_EQ(store.size(), 0U);
  EXPECT_NE(s.failures.front().error.find("another spec"), std::string::npos);
  EXPECT_NE(s.failures.back().error.find("wall_s"), std::string::npos);
}

TEST(Sweep, RejectsInvalidPlansAndOptions) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  SweepPlan plan = SweepPlan::fromGrid(smallGrid(2));
  const EpisodeFunction f = [](const EpisodeSpec& sp) { return syntheticEpisode(sp, false); };
  SweepOptions zero;
  zero.threads = 0;
  EXPECT_THROW((void)runSweep(plan, store, f, zero), std::invalid_argument);
  SweepPlan twice = plan;
  twice.specs.push_back(plan.specs.front());
  EXPECT_THROW((void)runSweep(twice, store, f), std::invalid_argument);
  SweepPlan bad = plan;
  bad.specs.front().policy = "vgn";
  EXPECT_THROW((void)runSweep(bad, store, f), std::invalid_argument);
  EXPECT_EQ(store.size(), 0U);
}

TEST(SweepProgress, LineFormat) {
  SweepProgress p;
  p.planned = 10;
  p.done = 5;
  p.elapsed_s = 182.0;  // 5 in 182 s: 1.6 ep/min, 5 more take 182 s
  EXPECT_EQ(formatProgressLine(p), "[==========>         ] 5/10  1.6 ep/min  ETA 3m02s");
  p.planned = 500;
  p.skipped = 20;
  p.done = 100;
  p.failed = 3;
  p.elapsed_s = 3090.0;  // 103 run in 51.5 min: 2.0 ep/min; 377 left
  EXPECT_EQ(formatProgressLine(p), "[====>               ] 123/500  2.0 ep/min  ETA 3h08m  3 failed");
  SweepProgress start;
  start.planned = 4;
  EXPECT_EQ(formatProgressLine(start, 4), "[>   ] 0/4  0.0 ep/min  ETA --");
  start.skipped = 4;
  EXPECT_EQ(formatProgressLine(start, 4), "[====] 4/4  0.0 ep/min  ETA 0s");
  EXPECT_EQ(formatDuration(59.4), "59s");
  EXPECT_EQ(formatDuration(3600.0), "1h00m");
  EXPECT_EQ(formatDuration(-1.0), "--");
}

TEST(SweepProgress, PlainLinesAtMostOncePerSecondRedrawOnATerminal) {
  SweepProgress p;
  p.planned = 100;
  std::ostringstream plain;
  ProgressPrinter printer(plain, false);
  for (int i = 0; i < 30; ++i) {  // an episode every 0.1 s for 3 s
    p.done = static_cast<std::size_t>(i + 1);
    p.elapsed_s = 0.1 * (i + 1);
    printer.update(p);
  }
  printer.update(p, true);
  const std::string text = plain.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  // About once a second over 3 s (3 lines), and the final line.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);

  std::ostringstream tty;
  ProgressPrinter redraw(tty, true);
  p.done = 1;
  p.elapsed_s = 1.0;
  redraw.update(p);
  p.done = 2;
  p.elapsed_s = 2.0;
  redraw.update(p);
  redraw.update(p, true);
  const std::string t = tty.str();
  EXPECT_EQ(std::count(t.begin(), t.end(), '\r'), 3);
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 1);
  EXPECT_EQ(t.back(), '\n');
}

}  // namespace
}  // namespace apm::experiments
