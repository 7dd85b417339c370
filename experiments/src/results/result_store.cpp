#include "apm/experiments/result_store.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <tuple>

#include <sqlite3.h>

#include "apm/experiments/episode_json.hpp"
#include "apm/json/parse.hpp"

namespace apm::experiments {
namespace {

// Column order of the table; reads and the schema check use the same list.
constexpr std::array<const char*, 31> kColumns{
    "id",           "sweep_key",      "cell_label",   "policy",       "scene_kind",
    "seed",         "quality_threshold", "stable_window", "ig_weight", "momentum",
    "outcome",      "detail",         "views",        "base_distance_m", "steps",
    "grasp_attempts", "grasp_quality", "plan_ms_mean", "plan_ms_max",  "wall_s",
    "criterion",    "attempts_json",  "config_json",  "detector",     "preset",
    "max_views",    "grasp_rule",     "baseline_arms", "exec_check", "grasp_choice",
    "table_check"};
// Versions 2 (after its upgrade to 3) and 3 had the first 24, version 4 the first 29.
constexpr std::size_t kVersion3Columns = 24;
constexpr std::size_t kVersion4Columns = 29;

// grasp_attempts and grasp_quality (the last attempt's) repeat what attempts_json holds, for
// queries by hand. Overrides are NULL when unset (the policy's default). Seeds are stored as the int64 with the
// same bits (SQLite has no unsigned type); the CHECKs keep strings the code can read back.
constexpr const char* kCreateSql = R"sql(
CREATE TABLE %TABLE% (
  id                INTEGER PRIMARY KEY,
  sweep_key         TEXT    NOT NULL,
  cell_label        TEXT    NOT NULL,
  policy            TEXT    NOT NULL,
  scene_kind        TEXT    NOT NULL CHECK (scene_kind IN ('simple', 'complex', 'complex_hard',
                                                            'complex_occluded')),
  seed              INTEGER NOT NULL,
  quality_threshold REAL,
  stable_window     INTEGER,
  ig_weight         REAL,
  momentum          REAL,
  outcome           TEXT    NOT NULL CHECK (outcome IN ('success', 'slipped', 'collided', 'missed',
                                                        'no_ik', 'no_arm_plan', 'abort')),
  detail            TEXT    NOT NULL,
  views             INTEGER NOT NULL,
  base_distance_m   REAL    NOT NULL,
  steps             INTEGER NOT NULL,
  grasp_attempts    INTEGER NOT NULL,
  grasp_quality     REAL    NOT NULL,
  plan_ms_mean      REAL    NOT NULL,
  plan_ms_max       REAL    NOT NULL,
  wall_s            REAL    NOT NULL,
  criterion         TEXT    NOT NULL CHECK (criterion IN ('reference', 'physical')),
  attempts_json     TEXT    NOT NULL,
  config_json       TEXT    NOT NULL,
  detector          TEXT    NOT NULL DEFAULT 'geometric' CHECK (detector IN ('geometric', 'vgn')),
  preset            TEXT    NOT NULL CHECK (preset IN ('reference', 'robot')),
  max_views         INTEGER,
  grasp_rule        TEXT    CHECK (grasp_rule IN ('any', 'side_only', 'actpermoma_side_only')),
  baseline_arms     TEXT    CHECK (baseline_arms IN ('reference', 'ranked', 'local_yaw')),
  exec_check        INTEGER CHECK (exec_check IN (0, 1)),
  grasp_choice      TEXT    CHECK (grasp_choice IN ('best_reach', 'best_quality_reachable')),
  table_check       INTEGER CHECK (table_check IN (0, 1)),
  UNIQUE (cell_label, scene_kind, seed)
);
)sql";

std::string createSql(const std::string& table) {
  std::string sql = kCreateSql;
  sql.replace(sql.find("%TABLE%"), 7, table);
  return sql;
}

// Version 2 had no detector column: every episode of it ran the geometric detector.
constexpr const char* kUpgradeFrom2Sql = R"sql(
ALTER TABLE episodes ADD COLUMN detector TEXT NOT NULL DEFAULT 'geometric'
  CHECK (detector IN ('geometric', 'vgn'));
)sql";

// Version 4 had no grasp choice and no table check: its episodes ran the preset's (NULL).
constexpr const char* kUpgradeFrom4Sql = R"sql(
ALTER TABLE episodes ADD COLUMN grasp_choice TEXT
  CHECK (grasp_choice IN ('best_reach', 'best_quality_reachable'));
ALTER TABLE episodes ADD COLUMN table_check INTEGER CHECK (table_check IN (0, 1));
)sql";

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& where) {
    if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
        SQLITE_OK)
      throw std::runtime_error(where + ": " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  void bindText(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void bindInt(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void bindReal(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void bindNull(int i) { sqlite3_bind_null(stmt_, i); }
  std::string text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : "";
  }
  bool isNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

std::string where(const std::filesystem::path& path) {
  return "results database " + path.string();
}

void exec(sqlite3* db, const char* sql, const std::string& context) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    std::string what = msg ? msg : sqlite3_errmsg(db);
    sqlite3_free(msg);
    throw std::runtime_error(context + ": " + what);
  }
}

std::int64_t singleInt(sqlite3* db, const std::string& sql, const std::string& context) {
  Statement st(db, sql, context);
  if (sqlite3_step(st.get()) != SQLITE_ROW) throw std::runtime_error(context + ": " + sqlite3_errmsg(db));
  return sqlite3_column_int64(st.get(), 0);
}

// Only called on files that already carry our user_version: anything else is someone's data.
// `count`: the columns of that version (the first ones of kColumns).
void checkColumns(sqlite3* db, const std::string& ctx, std::size_t count, std::int64_t version) {
  Statement st(db, "PRAGMA table_info(episodes)", ctx);
  std::vector<std::string> names;
  while (sqlite3_step(st.get()) == SQLITE_ROW) names.push_back(st.text(1));
  if (names.empty()) throw std::runtime_error(ctx + ": has no 'episodes' table");
  if (names.size() != count || !std::equal(names.begin(), names.end(), kColumns.begin()))
    throw std::runtime_error(ctx + ": the 'episodes' table has other columns than schema version " +
                             std::to_string(version));
}

void bindResult(Statement& st, const EpisodeResult& r, const std::string& sweep_key);
EpisodeResult readRow(const Statement& st, const std::string& ctx, bool with_setup);

// Versions 2 and 3 ran one setup, written out as overrides of the reference preset: their
// complex_hard was the occluder scene; ActPerMoMa alone refused top grasps; the baselines took
// arm and yaw from the reachability map; ActPerMoMa checked executability; 30 views.
void asVersion4(EpisodeSpec& spec) {
  if (spec.scene_kind == sim::SceneKind::ComplexHard) spec.scene_kind = sim::SceneKind::ComplexOccluded;
  PolicyOverrides& o = spec.overrides;
  o.grasp_rule = GraspRule::ActPerMoMaSideOnly;
  if (isActPerMoMaPolicy(spec.policy))
    o.exec_check = true;
  else
    o.baseline_arms = BaselineArms::Ranked;
  if (presetSetup(spec.preset, spec.scene_kind).max_views != 30) o.max_views = 30;
}

std::string columnList(std::size_t count) {
  std::string out;
  for (std::size_t c = 0; c < count; ++c) out += (c ? ", " : "") + std::string(kColumns[c]);
  return out;
}

// Rebuilds the table in the current schema (a CHECK cannot be altered in place): every row read
// as the old version wrote it, its spec as asVersion4 says, written again with its sweep key.
void rebuildAsVersion4(sqlite3* db, const std::string& ctx) {
  exec(db, createSql("episodes_v4").c_str(), ctx);
  Statement read(db, "SELECT " + columnList(kVersion3Columns) + " FROM episodes ORDER BY id", ctx);
  std::string insert = "INSERT INTO episodes_v4 (" + columnList(kColumns.size()).substr(4) +
                       ") VALUES (?";
  for (std::size_t c = 2; c < kColumns.size(); ++c) insert += ", ?";
  Statement write(db, insert + ")", ctx);
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(read.get())) == SQLITE_ROW) {
    EpisodeResult r = readRow(read, ctx, false);
    asVersion4(r.spec);
    sqlite3_reset(write.get());
    sqlite3_clear_bindings(write.get());
    bindResult(write, r, read.text(1));
    if (sqlite3_step(write.get()) != SQLITE_DONE)
      throw std::runtime_error(ctx + ": upgrading row " +
                               std::to_string(sqlite3_column_int64(read.get(), 0)) + ": " +
                               sqlite3_errmsg(db));
  }
  if (rc != SQLITE_DONE) throw std::runtime_error(ctx + ": " + sqlite3_errmsg(db));
  exec(db, "DROP TABLE episodes", ctx);
  exec(db, "ALTER TABLE episodes_v4 RENAME TO episodes", ctx);
}

// In one transaction, unless another writer upgraded it first.
void upgrade(sqlite3* db, const std::string& ctx) {
  exec(db, "BEGIN IMMEDIATE", ctx);
  try {
    const std::int64_t version = singleInt(db, "PRAGMA user_version", ctx);
    if (version == 2) exec(db, kUpgradeFrom2Sql, ctx + ": upgrading schema version 2");
    if (version == 2 || version == 3)
      rebuildAsVersion4(db, ctx + ": upgrading schema version " + std::to_string(version));
    if (version == 4) exec(db, kUpgradeFrom4Sql, ctx + ": upgrading schema version 4");
    if (version >= 2 && version <= 4)
      exec(db, ("PRAGMA user_version = " + std::to_string(ResultStore::kSchemaVersion)).c_str(), ctx);
    exec(db, "COMMIT", ctx);
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void bindResult(Statement& st, const EpisodeResult& r, const std::string& sweep_key) {
  const PolicyOverrides& o = r.spec.overrides;
  int i = 0;
  st.bindText(++i, sweep_key);
  st.bindText(++i, cellLabel(r.spec));
  st.bindText(++i, r.spec.policy);
  st.bindText(++i, sim::sceneKindName(r.spec.scene_kind));
  st.bindInt(++i, static_cast<std::int64_t>(r.spec.seed));
  o.quality_threshold ? st.bindReal(++i, *o.quality_threshold) : st.bindNull(++i);
  o.stable_window ? st.bindInt(++i, *o.stable_window) : st.bindNull(++i);
  o.ig_weight ? st.bindReal(++i, *o.ig_weight) : st.bindNull(++i);
  o.momentum ? st.bindReal(++i, *o.momentum) : st.bindNull(++i);
  st.bindText(++i, toString(r.outcome));
  st.bindText(++i, r.detail);
  st.bindInt(++i, r.views);
  st.bindReal(++i, r.base_distance_m);
  st.bindInt(++i, r.steps);
  st.bindInt(++i, r.graspAttempts());
  st.bindReal(++i, r.lastGraspQuality());
  st.bindReal(++i, r.plan_ms_mean);
  st.bindReal(++i, r.plan_ms_max);
  st.bindReal(++i, r.wall_s);
  st.bindText(++i, toString(r.spec.criterion));
  st.bindText(++i, toJson(r.attempts).dump());
  st.bindText(++i, r.config_json);
  st.bindText(++i, toString(r.spec.detector));
  st.bindText(++i, toString(r.spec.preset));
  o.max_views ? st.bindInt(++i, *o.max_views) : st.bindNull(++i);
  o.grasp_rule ? st.bindText(++i, toString(*o.grasp_rule)) : st.bindNull(++i);
  o.baseline_arms ? st.bindText(++i, toString(*o.baseline_arms)) : st.bindNull(++i);
  o.exec_check ? st.bindInt(++i, *o.exec_check ? 1 : 0) : st.bindNull(++i);
  o.grasp_choice ? st.bindText(++i, toString(*o.grasp_choice)) : st.bindNull(++i);
  o.table_check ? st.bindInt(++i, *o.table_check ? 1 : 0) : st.bindNull(++i);
}

int toInt(std::int64_t v, const std::string& ctx, const char* column) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw std::runtime_error(ctx + ": column " + column + " out of range");
  return static_cast<int>(v);
}

// The setup columns (24 on): preset and the setup's overrides.
void readSetup(const Statement& st, EpisodeSpec& spec) {
  sqlite3_stmt* s = st.get();
  spec.preset = presetFromString(st.text(24));
  PolicyOverrides& o = spec.overrides;
  if (!st.isNull(25)) o.max_views = static_cast<int>(sqlite3_column_int64(s, 25));
  if (!st.isNull(26)) o.grasp_rule = graspRuleFromString(st.text(26));
  if (!st.isNull(27)) o.baseline_arms = baselineArmsFromString(st.text(27));
  if (!st.isNull(28)) o.exec_check = sqlite3_column_int64(s, 28) != 0;
  if (!st.isNull(29)) o.grasp_choice = graspChoiceFromString(st.text(29));
  if (!st.isNull(30)) o.table_check = sqlite3_column_int64(s, 30) != 0;
}

// Column indices follow kColumns; with_setup: the row has the setup columns (version 4).
EpisodeResult readRow(const Statement& st, const std::string& ctx, bool with_setup) {
  sqlite3_stmt* s = st.get();
  EpisodeResult r;
  r.spec.policy = st.text(3);
  try {
    r.spec.scene_kind = sim::sceneKindFromName(st.text(4));
    r.outcome = episodeOutcomeFromString(st.text(10));
    r.spec.criterion = successCriterionFromString(st.text(20));
    r.spec.detector = graspDetectorFromString(st.text(23));
    r.attempts = graspAttemptsFromJson(apm::json::parse(st.text(21), "attempts_json"));
    if (with_setup) readSetup(st, r.spec);
  } catch (const std::exception& e) {
    throw std::runtime_error(ctx + ": row " + std::to_string(sqlite3_column_int64(s, 0)) + ": " +
                             e.what());
  }
  r.spec.seed = static_cast<std::uint64_t>(sqlite3_column_int64(s, 5));
  PolicyOverrides& o = r.spec.overrides;
  if (!st.isNull(6)) o.quality_threshold = sqlite3_column_double(s, 6);
  if (!st.isNull(7)) o.stable_window = toInt(sqlite3_column_int64(s, 7), ctx, "stable_window");
  if (!st.isNull(8)) o.ig_weight = sqlite3_column_double(s, 8);
  if (!st.isNull(9)) o.momentum = sqlite3_column_double(s, 9);
  r.detail = st.text(11);
  r.views = toInt(sqlite3_column_int64(s, 12), ctx, "views");
  r.base_distance_m = sqlite3_column_double(s, 13);
  r.steps = toInt(sqlite3_column_int64(s, 14), ctx, "steps");
  r.plan_ms_mean = sqlite3_column_double(s, 17);
  r.plan_ms_max = sqlite3_column_double(s, 18);
  r.wall_s = sqlite3_column_double(s, 19);
  r.config_json = st.text(22);
  return r;
}

std::string describe(const EpisodeSpec& s) {
  return "cell '" + cellLabel(s) + "', scene " + sim::sceneKindName(s.scene_kind) + ", seed " +
         std::to_string(s.seed);
}

}  // namespace

ResultStore::ResultStore(const std::filesystem::path& path, Open mode) : path_(path) {
  const std::string ctx = where(path_);
  std::error_code ec;
  const bool exists = std::filesystem::exists(path_, ec);
  if (mode == Open::ExistingOnly && !exists) throw std::runtime_error(ctx + ": does not exist");
  if (exists && !std::filesystem::is_regular_file(path_, ec))
    throw std::runtime_error(ctx + ": not a regular file");

  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;  // mutex_ serialises all use
  if (mode == Open::CreateIfMissing) flags |= SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string what = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw std::runtime_error(ctx + ": cannot open: " + what);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, 10000);  // another process (a second sweep) may hold the write lock
    // Read-only checks first: a foreign file must not be written to.
    const std::int64_t version = singleInt(db_, "PRAGMA user_version", ctx + ": cannot read");
    if (version == 0) {
      // New (or empty) file: create the schema, unless another writer beat us to it.
      exec(db_, "BEGIN IMMEDIATE", ctx);
      try {
        const std::int64_t v = singleInt(db_, "PRAGMA user_version", ctx);
        const std::int64_t objects = singleInt(db_, "SELECT count(*) FROM sqlite_master", ctx);
        if (v == 0 && objects != 0)
          throw std::runtime_error(ctx + ": a SQLite database of another program (user_version 0, " +
                                   std::to_string(objects) + " schema objects)");
        if (v == 0) {
          exec(db_, createSql("episodes").c_str(), ctx);
          exec(db_, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(), ctx);
        }
        exec(db_, "COMMIT", ctx);
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    } else if (version >= 2 && version <= 4) {
      checkColumns(db_, ctx,
                   version == 4 ? kVersion4Columns : kVersion3Columns - (version == 2 ? 1 : 0),
                   version);
      upgrade(db_, ctx);
    } else if (version != kSchemaVersion) {
      throw std::runtime_error(ctx + ": schema version " + std::to_string(version) +
                               ", this program reads version " + std::to_string(kSchemaVersion));
    }
    checkColumns(db_, ctx, kColumns.size(), kSchemaVersion);
    // WAL: a commit is one append to the log, so a killed writer never damages committed rows.
    // NORMAL sync keeps that guarantee against process death (not against power loss), without
    // an fsync per episode.
    Statement wal(db_, "PRAGMA journal_mode = WAL", ctx);
    if (sqlite3_step(wal.get()) != SQLITE_ROW || wal.text(0) != "wal")
      throw std::runtime_error(ctx + ": cannot switch to WAL journal mode");
    exec(db_, "PRAGMA synchronous = NORMAL", ctx);
  } catch (...) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

ResultStore::~ResultStore() { sqlite3_close_v2(db_); }

void ResultStore::insert(const EpisodeResult& result, const std::string& sweep_key) {
  insert(std::vector<EpisodeResult>{result}, sweep_key);
}

void ResultStore::insert(const std::vector<EpisodeResult>& results, const std::string& sweep_key) {
  const std::string ctx = where(path_);
  for (const EpisodeResult& r : results)
    if (std::string err = validateEpisodeResult(r); !err.empty())
      throw std::invalid_argument(ctx + ": cannot store " + describe(r.spec) + ": " + err);
  if (results.empty()) return;

  std::string sql = "INSERT INTO episodes (";
  for (std::size_t c = 1; c < kColumns.size(); ++c) sql += (c > 1 ? ", " : "") + std::string(kColumns[c]);
  sql += ") VALUES (";
  for (std::size_t c = 1; c < kColumns.size(); ++c) sql += c > 1 ? ", ?" : "?";
  sql += ")";

  const std::lock_guard lock(mutex_);
  exec(db_, "BEGIN IMMEDIATE", ctx);
  try {
    Statement st(db_, sql, ctx);
    for (const EpisodeResult& r : results) {
      sqlite3_reset(st.get());
      sqlite3_clear_bindings(st.get());
      bindResult(st, r, sweep_key);
      const int rc = sqlite3_step(st.get());
      if (rc == SQLITE_CONSTRAINT_UNIQUE)
        throw DuplicateEpisodeError(ctx + ": already stored: " + describe(r.spec));
      if (rc != SQLITE_DONE)
        throw std::runtime_error(ctx + ": insert " + describe(r.spec) + ": " + sqlite3_errmsg(db_));
    }
    exec(db_, "COMMIT", ctx);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

bool ResultStore::contains(const EpisodeSpec& spec) const {
  const std::string ctx = where(path_);
  const std::lock_guard lock(mutex_);
  Statement st(db_,
               "SELECT 1 FROM episodes WHERE cell_label = ? AND scene_kind = ? AND seed = ?", ctx);
  st.bindText(1, cellLabel(spec));
  st.bindText(2, sim::sceneKindName(spec.scene_kind));
  st.bindInt(3, static_cast<std::int64_t>(spec.seed));
  const int rc = sqlite3_step(st.get());
  if (rc != SQLITE_ROW && rc != SQLITE_DONE)
    throw std::runtime_error(ctx + ": " + sqlite3_errmsg(db_));
  return rc == SQLITE_ROW;
}

std::size_t ResultStore::size() const {
  const std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(singleInt(db_, "SELECT count(*) FROM episodes", where(path_)));
}

std::vector<EpisodeResult> ResultStore::all() const { return query({}); }

std::vector<EpisodeResult> ResultStore::query(const ResultFilter& filter) const {
  const std::string ctx = where(path_);
  std::string sql = "SELECT ";
  for (std::size_t c = 0; c < kColumns.size(); ++c) sql += (c ? ", " : "") + std::string(kColumns[c]);
  sql += " FROM episodes WHERE 1";
  std::vector<std::string> binds;
  const auto addFilter = [&](const char* column, const std::optional<std::string>& value) {
    if (!value) return;
    sql += std::string(" AND ") + column + " = ?";
    binds.push_back(*value);
  };
  addFilter("policy", filter.policy);
  addFilter("cell_label", filter.cell_label);
  addFilter("scene_kind", filter.scene_kind
                              ? std::optional<std::string>(sim::sceneKindName(*filter.scene_kind))
                              : std::nullopt);
  addFilter("sweep_key", filter.sweep_key);

  // (scene kind, cell label, seed) per row, for a sort that does not depend on insertion order.
  std::vector<std::tuple<sim::SceneKind, std::string, std::uint64_t, EpisodeResult>> rows;
  {
    const std::lock_guard lock(mutex_);
    Statement st(db_, sql, ctx);
    for (std::size_t i = 0; i < binds.size(); ++i) st.bindText(static_cast<int>(i + 1), binds[i]);
    int rc = SQLITE_ROW;
    while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
      EpisodeResult r = readRow(st, ctx, true);
      rows.emplace_back(r.spec.scene_kind, st.text(2), r.spec.seed, std::move(r));
    }
    if (rc != SQLITE_DONE) throw std::runtime_error(ctx + ": " + sqlite3_errmsg(db_));
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  std::vector<EpisodeResult> out;
  out.reserve(rows.size());
  for (auto& row : rows) out.push_back(std::move(std::get<3>(row)));
  return out;
}

}  // namespace apm::experiments
