#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <thread>

#include <sqlite3.h>

#include "apm/experiments/result_store.hpp"
#include "synthetic_episode.hpp"
#include "sqlite_exec.hpp"
#include "temp_dir.hpp"

namespace apm::experiments {
namespace {

using test::syntheticEpisode;
using test::TempDir;

EpisodeSpec spec(const std::string& policy, sim::SceneKind kind, std::uint64_t seed) {
  EpisodeSpec s;
  s.policy = policy;
  s.scene_kind = kind;
  s.seed = seed;
  return s;
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The message of a std::runtime_error thrown by opening `path`, or "" when it opens.
std::string openError(const std::filesystem::path& path,
                      ResultStore::Open mode = ResultStore::Open::CreateIfMissing) {
  try {
    const ResultStore store(path, mode);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

using test::execSql;

TEST(ResultStore, RoundTripsEveryFieldOnARealFile) {
  const TempDir dir;
  const auto path = dir / "results.db";
  std::vector<EpisodeResult> in;
  EpisodeResult big = syntheticEpisode(spec("breyer", sim::SceneKind::ComplexHard,
                                            std::numeric_limits<std::uint64_t>::max()), false);
  big.spec.overrides.quality_threshold = 0.7;
  big.spec.overrides.stable_window = 5;
  big.spec.overrides.ig_weight = 3.0;
  big.spec.overrides.momentum = 0.0;
  big.spec.overrides.grasp_choice = core::GraspChoice::BestQualityReachable;
  big.spec.overrides.table_check = true;
  big.config_json = "{\"a\":1}";
  big.detail = std::string("nul \0 inside", 12);
  in.push_back(big);
  for (std::uint64_t seed = 0; seed < 5; ++seed)
    in.push_back(syntheticEpisode(spec("naive", sim::SceneKind::Simple, seed), false));
  {
    ResultStore store(path);
    store.insert(in, "key-1");
    EXPECT_EQ(store.size(), in.size());
  }
  ASSERT_TRUE(std::filesystem::is_regular_file(path));
  const ResultStore store(path, ResultStore::Open::ExistingOnly);  // reopening keeps the rows
  const std::vector<EpisodeResult> out = store.all();
  ASSERT_EQ(out.size(), in.size());
  // all() sorts by scene kind, cell, seed: the naive simple rows come first.
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(out[i], in[i + 1]);
  EXPECT_EQ(out[5], big);
  EXPECT_TRUE(store.contains(big.spec));
  EXPECT_TRUE(store.contains(in[3].spec));
  EpisodeSpec other = big.spec;
  other.overrides.momentum = 700.0;  // another cell
  EXPECT_FALSE(store.contains(other));
  EXPECT_FALSE(store.contains(spec("naive", sim::SceneKind::Complex, 0)));
}

TEST(ResultStore, QueryFiltersByPolicyCellSceneAndSweepKey) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  EpisodeSpec q7 = spec("actpermoma", sim::SceneKind::Complex, 1);
  q7.overrides.quality_threshold = 0.7;
  store.insert({syntheticEpisode(spec("actpermoma", sim::SceneKind::Complex, 1), false),
                syntheticEpisode(q7, false),
                syntheticEpisode(spec("actpermoma", sim::SceneKind::Simple, 1), false)},
               "a");
  store.insert(syntheticEpisode(spec("naive", sim::SceneKind::Complex, 2), false), "b");
  ResultFilter f;
  f.policy = "actpermoma";
  EXPECT_EQ(store.query(f).size(), 3U);
  f.scene_kind = sim::SceneKind::Complex;
  EXPECT_EQ(store.query(f).size(), 2U);
  f.cell_label = "actpermoma q=0.7";
  ASSERT_EQ(store.query(f).size(), 1U);
  EXPECT_EQ(store.query(f)[0].spec, q7);
  ResultFilter by_key;
  by_key.sweep_key = "b";
  ASSERT_EQ(store.query(by_key).size(), 1U);
  EXPECT_EQ(store.query(by_key)[0].spec.policy, "naive");
  EXPECT_EQ(store.all().size(), 4U);
}

TEST(ResultStore, UniqueKeyRejectsDuplicatesAndTheWholeBatch) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  const EpisodeResult a = syntheticEpisode(spec("random", sim::SceneKind::Simple, 7), false);
  store.insert(a);
  EpisodeResult again = a;
  again.outcome = EpisodeOutcome::Success;  // same key, other numbers: still a duplicate
  EXPECT_THROW(store.insert(again), DuplicateEpisodeError);
  // A batch with one duplicate stores nothing of the batch.
  const EpisodeResult fresh = syntheticEpisode(spec("random", sim::SceneKind::Simple, 8), false);
  try {
    store.insert({fresh, a});
    FAIL() << "expected DuplicateEpisodeError";
  } catch (const DuplicateEpisodeError& e) {
    EXPECT_NE(std::string(e.what()).find("cell 'random', scene simple, seed 7"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(store.contains(fresh.spec));
  EXPECT_THROW(store.insert({fresh, fresh}), DuplicateEpisodeError);
  EXPECT_EQ(store.size(), 1U);
  ASSERT_EQ(store.all().size(), 1U);
  EXPECT_EQ(store.all()[0], a);
}

TEST(ResultStore, InvalidResultsAreNotStored) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  EpisodeResult r = syntheticEpisode(spec("naive", sim::SceneKind::Simple, 1), false);
  r.base_distance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(store.insert(r), std::invalid_argument);
  r = syntheticEpisode(spec("naive", sim::SceneKind::Simple, 1), false);
  r.spec.policy = "unknown";
  EXPECT_THROW(store.insert(r), std::invalid_argument);
  EXPECT_EQ(store.size(), 0U);
}

TEST(ResultStore, NonDatabaseFileIsRejectedWithThePathAndLeftUntouched) {
  const TempDir dir;
  const auto path = dir / "notes.db";
  {
    std::ofstream f(path, std::ios::binary);
    f << "these are my notes, not a database\n";
    for (int i = 0; i < 200; ++i) f << "line " << i << "\n";
  }
  const std::string before = readBytes(path);
  const std::string err = openError(path);
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_NE(err.find("not a database"), std::string::npos) << err;
  EXPECT_EQ(readBytes(path), before);
  EXPECT_FALSE(std::filesystem::exists(dir / "notes.db-wal"));
  EXPECT_FALSE(std::filesystem::exists(dir / "notes.db-journal"));
}

TEST(ResultStore, WrongSchemaVersionIsRejectedAndLeftUntouched) {
  const TempDir dir;
  const auto path = dir / "old.db";
  { ResultStore store(path); }
  execSql(path, "PRAGMA user_version = 7");
  const std::string before = readBytes(path);
  const std::string err = openError(path);
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_NE(err.find("schema version 7"), std::string::npos) << err;
  EXPECT_EQ(readBytes(path), before);
}

// Schema version 3 as that program created it (the table and two rows, written by hand).
constexpr const char* kVersion3File = R"sql(
CREATE TABLE episodes (
  id INTEGER PRIMARY KEY, sweep_key TEXT NOT NULL, cell_label TEXT NOT NULL, policy TEXT NOT NULL,
  scene_kind TEXT NOT NULL CHECK (scene_kind IN ('simple', 'complex', 'complex_hard')),
  seed INTEGER NOT NULL, quality_threshold REAL, stable_window INTEGER, ig_weight REAL,
  momentum REAL, outcome TEXT NOT NULL, detail TEXT NOT NULL, views INTEGER NOT NULL,
  base_distance_m REAL NOT NULL, steps INTEGER NOT NULL, grasp_attempts INTEGER NOT NULL,
  grasp_quality REAL NOT NULL, plan_ms_mean REAL NOT NULL, plan_ms_max REAL NOT NULL,
  wall_s REAL NOT NULL, criterion TEXT NOT NULL, attempts_json TEXT NOT NULL,
  config_json TEXT NOT NULL, detector TEXT NOT NULL DEFAULT 'geometric',
  UNIQUE (cell_label, scene_kind, seed));
INSERT INTO episodes VALUES (1, 'k1', 'actpermoma q=0.7', 'actpermoma', 'complex_hard', 5, 0.7,
  NULL, NULL, NULL, 'abort', 'view budget', 30, 4.5, 30, 0, 0.0, 9.0, 12.0, 20.0, 'reference',
  '[]', '{"commit":"old"}', 'geometric');
INSERT INTO episodes VALUES (2, 'k1', 'naive physical', 'naive', 'simple', 6, NULL, NULL, NULL,
  NULL, 'success', 'lifted', 5, 1.2, 5, 0, 0.0, 8.0, 9.0, 4.0, 'physical', '[]', '{}', 'geometric');
PRAGMA user_version = 3;
)sql";

TEST(ResultStore, AVersion3FileIsUpgradedWithTheSetupItsEpisodesRanWith) {
  const TempDir dir;
  const auto path = dir / "v3.db";
  execSql(path, kVersion3File);
  {
    ResultStore store(path);
    const std::vector<EpisodeResult> rows = store.all();
    ASSERT_EQ(rows.size(), 2u);
    const EpisodeResult& naive = rows[0];  // simple sorts first
    const EpisodeResult& act = rows[1];
    // The old hard scenes were the occluder construction; ActPerMoMa alone refused top grasps
    // and checked executability; the baselines were ranked by the map.
    EXPECT_EQ(act.spec.scene_kind, sim::SceneKind::ComplexOccluded);
    EXPECT_EQ(act.spec.preset, Preset::Reference);
    EXPECT_EQ(act.spec.overrides.grasp_rule, GraspRule::ActPerMoMaSideOnly);
    EXPECT_EQ(act.spec.overrides.exec_check, true);
    EXPECT_EQ(act.spec.overrides.baseline_arms, std::nullopt);
    EXPECT_EQ(act.spec.overrides.quality_threshold, 0.7);
    EXPECT_EQ(act.config_json, "{\"commit\":\"old\"}");
    EXPECT_EQ(cellLabel(act.spec), "actpermoma q=0.7 rule=actpermoma_side_only exec_check=on");
    EXPECT_EQ(naive.spec.overrides.baseline_arms, BaselineArms::Ranked);
    EXPECT_EQ(naive.spec.overrides.exec_check, std::nullopt);
    EXPECT_EQ(cellLabel(naive.spec), "naive rule=actpermoma_side_only arms=ranked physical");
    // A new sweep's episode of the same policy, scene and seed is not taken for an old one.
    EpisodeSpec fresh = spec("naive", sim::SceneKind::Simple, 6);
    fresh.criterion = SuccessCriterion::Physical;
    EXPECT_FALSE(store.contains(fresh));
    EXPECT_TRUE(store.contains(naive.spec));
    EXPECT_NO_THROW(store.insert(syntheticEpisode(fresh, false)));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT sweep_key FROM episodes WHERE seed = 5", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "k1");
  sqlite3_finalize(st);
  sqlite3_close(db);
  EXPECT_EQ(ResultStore(path).size(), 3u);
}

// Schema version 4 (the setup columns, no grasp choice) with one row, written by hand.
constexpr const char* kVersion4File = R"sql(
CREATE TABLE episodes (
  id INTEGER PRIMARY KEY, sweep_key TEXT NOT NULL, cell_label TEXT NOT NULL, policy TEXT NOT NULL,
  scene_kind TEXT NOT NULL, seed INTEGER NOT NULL, quality_threshold REAL, stable_window INTEGER,
  ig_weight REAL, momentum REAL, outcome TEXT NOT NULL, detail TEXT NOT NULL,
  views INTEGER NOT NULL, base_distance_m REAL NOT NULL, steps INTEGER NOT NULL,
  grasp_attempts INTEGER NOT NULL, grasp_quality REAL NOT NULL, plan_ms_mean REAL NOT NULL,
  plan_ms_max REAL NOT NULL, wall_s REAL NOT NULL, criterion TEXT NOT NULL,
  attempts_json TEXT NOT NULL, config_json TEXT NOT NULL, detector TEXT NOT NULL,
  preset TEXT NOT NULL, max_views INTEGER, grasp_rule TEXT, baseline_arms TEXT,
  exec_check INTEGER, UNIQUE (cell_label, scene_kind, seed));
INSERT INTO episodes VALUES (1, 'k4', 'actpermoma exec_check=on', 'actpermoma', 'complex', 9,
  NULL, NULL, NULL, NULL, 'success', 'lifted', 12, 3.0, 12, 1, 0.9, 9.0, 12.0, 20.0,
  'reference', '[]', '{}', 'geometric', 'reference', NULL, NULL, NULL, 1);
PRAGMA user_version = 4;
)sql";

TEST(ResultStore, AVersion4FileGainsTheGraspChoiceItsEpisodesDidNotOverride) {
  const TempDir dir;
  const auto path = dir / "v4.db";
  execSql(path, kVersion4File);
  ResultStore store(path);
  const std::vector<EpisodeResult> rows = store.all();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].spec.overrides.exec_check, true);
  EXPECT_EQ(rows[0].spec.overrides.grasp_choice, std::nullopt);  // the preset's: best_reach
  EXPECT_EQ(rows[0].spec.overrides.table_check, std::nullopt);
  EXPECT_EQ(resolvedSetup(rows[0].spec).grasp_choice, core::GraspChoice::BestReach);
  EXPECT_TRUE(store.contains(rows[0].spec));
  EpisodeSpec quality = rows[0].spec;
  quality.overrides.grasp_choice = core::GraspChoice::BestQualityReachable;
  EXPECT_FALSE(store.contains(quality));
  EXPECT_NO_THROW(store.insert(syntheticEpisode(quality, true)));
  EXPECT_EQ(ResultStore(path).size(), 2u);
}

TEST(ResultStore, AVersion3FileWithOtherColumnsIsRejectedAndLeftUntouched) {
  const TempDir dir;
  const auto path = dir / "v3.db";
  execSql(path, "CREATE TABLE episodes (x INTEGER); PRAGMA user_version = 3;");
  const std::string before = readBytes(path);
  const std::string err = openError(path);
  EXPECT_NE(err.find("other columns than schema version 3"), std::string::npos) << err;
  EXPECT_EQ(readBytes(path), before);
}

TEST(ResultStore, ForeignSqliteDatabaseIsRejectedAndLeftUntouched) {
  const TempDir dir;
  const auto path = dir / "other.db";
  execSql(path, "CREATE TABLE contacts (name TEXT); INSERT INTO contacts VALUES ('x');");
  const std::string before = readBytes(path);
  const std::string err = openError(path);
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_NE(err.find("another program"), std::string::npos) << err;
  EXPECT_EQ(readBytes(path), before);

  // Our version number but not our table.
  const auto path2 = dir / "fake.db";
  execSql(path2, "CREATE TABLE episodes (x INTEGER); PRAGMA user_version = " +
                 std::to_string(ResultStore::kSchemaVersion) + ";");
  const std::string err2 = openError(path2);
  EXPECT_NE(err2.find(path2.string()), std::string::npos) << err2;
  EXPECT_NE(err2.find("other columns"), std::string::npos) << err2;

  // A results file of an older schema: named, not upgraded, left as it was.
  const auto path3 = dir / "old.db";
  execSql(path3, "CREATE TABLE episodes (x INTEGER); PRAGMA user_version = 1;");
  const std::string old_before = readBytes(path3);
  const std::string err3 = openError(path3);
  EXPECT_NE(err3.find("schema version 1, this program reads version " +
                      std::to_string(ResultStore::kSchemaVersion)),
            std::string::npos)
      << err3;
  EXPECT_EQ(readBytes(path3), old_before);
}

TEST(ResultStore, MissingFileWithExistingOnlyAndUnopenablePaths) {
  const TempDir dir;
  const auto path = dir / "absent.db";
  const std::string err = openError(path, ResultStore::Open::ExistingOnly);
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path));
  const auto nodir = dir / "no" / "such" / "dir" / "r.db";
  EXPECT_NE(openError(nodir).find(nodir.string()), std::string::npos);
  EXPECT_NE(openError(dir.path()).find("not a regular file"), std::string::npos);
}

TEST(ResultStore, ConcurrentInsertsFromSeveralThreads) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  constexpr int kThreads = 4;
  constexpr std::uint64_t kPerThread = 50;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&store, t] {
      for (std::uint64_t i = 0; i < kPerThread; ++i)
        store.insert(syntheticEpisode(
            spec("actpermoma", sim::SceneKind::Complex, static_cast<std::uint64_t>(t) * kPerThread + i),
            false));
    });
  for (auto& t : threads) t.join();
  const auto all = store.all();
  ASSERT_EQ(all.size(), kThreads * kPerThread);
  for (std::uint64_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].spec.seed, i);  // sorted, all there
}

}  // namespace
}  // namespace apm::experiments
