// A sweep process killed with SIGKILL in the middle of writing: the database must stay intact,
// keep every row committed before the kill, and a resumed sweep must fill in exactly the rest.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <set>
#include <thread>

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include "apm/experiments/sweep.hpp"
#include "synthetic_episode.hpp"
#include "temp_dir.hpp"

namespace apm::experiments {
namespace {

SweepPlan bigPlan() {
  SweepGrid g;
  g.policies = {"naive", "actpermoma"};
  g.scene_kinds = {sim::SceneKind::Simple, sim::SceneKind::Complex, sim::SceneKind::ComplexHard};
  g.seeds = 500;  // 3000 episodes of >= 1 ms on 2 threads: >= 1.5 s, killed long before the end
  return SweepPlan::fromGrid(g);
}

std::string integrityCheck(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open";
  }
  sqlite3_stmt* st = nullptr;
  std::string result = "no result";
  if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    result = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return result;
}

TEST(SweepKilledProcess, ResumeAfterSigkillLosesAndDuplicatesNothing) {
  const test::TempDir dir;
  const auto path = dir / "killed.db";
  const SweepPlan plan = bigPlan();
  { const ResultStore create(path); }  // schema in place before the child starts writing

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child: no gtest macros, leave with _exit so nothing of the parent's state runs twice.
    try {
      ResultStore store(path);
      SweepOptions opt;
      opt.threads = 2;
      (void)runSweep(plan, store, [](const EpisodeSpec& s) { return test::syntheticEpisode(s); }, opt);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }

  std::size_t seen = 0;
  {
    const ResultStore watcher(path, ResultStore::Open::ExistingOnly);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while ((seen = watcher.size()) < 40 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended on its own (status " << status << ")";
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  ASSERT_GE(seen, 40U);

  EXPECT_EQ(integrityCheck(path), "ok");
  ResultStore store(path, ResultStore::Open::ExistingOnly);
  const std::vector<EpisodeResult> kept = store.all();
  EXPECT_GE(kept.size(), seen);  // nothing committed was lost
  EXPECT_LT(kept.size(), plan.size());
  std::set<std::pair<std::uint64_t, std::string>> keys;
  for (const EpisodeResult& r : kept) {
    EXPECT_EQ(r, test::syntheticEpisode(r.spec, false));  // every kept row is whole
    keys.insert({r.spec.seed, cellLabel(r.spec) + sim::sceneKindName(r.spec.scene_kind)});
  }
  EXPECT_EQ(keys.size(), kept.size());

  SweepOptions opt;
  opt.threads = 2;
  const SweepSummary resumed =
      runSweep(plan, store, [](const EpisodeSpec& s) { return test::syntheticEpisode(s, false); }, opt);
  EXPECT_EQ(resumed.skipped, kept.size());
  EXPECT_EQ(resumed.done, plan.size() - kept.size());
  EXPECT_EQ(resumed.failed, 0U);

  std::vector<EpisodeResult> expected;
  for (const EpisodeSpec& s : plan.specs) expected.push_back(test::syntheticEpisode(s, false));
  ResultStore reference(dir / "reference.db");
  reference.insert(expected);
  EXPECT_EQ(store.all(), reference.all());
  EXPECT_EQ(integrityCheck(path), "ok");
}

}  // namespace
}  // namespace apm::experiments
