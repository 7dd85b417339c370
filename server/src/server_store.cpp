#include "apm/server/server_store.hpp"
#include <iostream>
#include <stdexcept>
#include <system_error>

#include "apm/json/json_error.hpp"
#include "apm/json/parse.hpp"
#include "sqlite_db.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

constexpr const char* kCreateSql = R"sql(
CREATE TABLE scenes (
  id TEXT PRIMARY KEY, seq INTEGER NOT NULL UNIQUE, kind TEXT NOT NULL, seed INTEGER NOT NULL,
  scene_json TEXT NOT NULL);
CREATE TABLE episodes (
  id TEXT PRIMARY KEY, seq INTEGER NOT NULL UNIQUE, status TEXT NOT NULL, steps INTEGER NOT NULL,
  view_json TEXT NOT NULL, request_json TEXT NOT NULL);
CREATE INDEX episodes_by_status ON episodes (status, seq);
CREATE TABLE steps (
  episode_id TEXT NOT NULL, idx INTEGER NOT NULL, snapshot_json TEXT NOT NULL,
  PRIMARY KEY (episode_id, idx));
CREATE TABLE sweeps (
  id TEXT PRIMARY KEY, seq INTEGER NOT NULL UNIQUE, status TEXT NOT NULL,
  spec_json TEXT NOT NULL, progress_json TEXT NOT NULL);
)sql";

constexpr const char* kActiveStatuses = "('queued', 'running', 'paused')";

// A fresh file gets our schema; anything else must already carry our application id and version.
void openSchema(const SqliteDb& db) {
  const std::int64_t app = db.scalar("PRAGMA application_id");
  const std::int64_t objects = db.scalar("SELECT count(*) FROM sqlite_master");
  if (app == 0 && objects == 0) {
    SqliteTransaction tx(db);
    db.exec(kCreateSql);
    db.exec("PRAGMA application_id = " + std::to_string(ServerStore::kApplicationId));
    db.exec("PRAGMA user_version = " + std::to_string(ServerStore::kSchemaVersion));
    tx.commit();
    return;
  }
  if (app != ServerStore::kApplicationId)
    throw std::runtime_error(db.context() + ": a SQLite database of another program (application_id " +
                             std::to_string(app) + ", " + std::to_string(objects) + " schema objects)");
  const std::int64_t version = db.scalar("PRAGMA user_version");
  if (version != ServerStore::kSchemaVersion)
    throw std::runtime_error(db.context() + ": schema version " + std::to_string(version) +
                             ", this server reads version " + std::to_string(ServerStore::kSchemaVersion));
}

nlohmann::json parseStored(const std::string& text, const SqliteDb& db, const std::string& what) {
  try {
    return apm::json::parse(text, what);
  } catch (const apm::json::JsonError& e) {
    throw std::runtime_error(db.context() + ": " + e.what());
  }
}

}  // namespace

std::uint64_t idNumber(const std::string& id, const std::string& prefix) {
  if (id.size() <= prefix.size() || id.compare(0, prefix.size(), prefix) != 0) return 0;
  std::uint64_t n = 0;
  for (std::size_t i = prefix.size(); i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9' || n > (UINT64_MAX - 9) / 10) return 0;
    n = n * 10 + static_cast<std::uint64_t>(id[i] - '0');
  }
  return n;
}

ServerStore::ServerStore(const std::filesystem::path& path) : path_(path) {
  if (path_.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path_.parent_path(), ec);
    if (ec)
      throw std::runtime_error("server database " + path_.string() + ": cannot create its folder: " +
                               ec.message());
  }
  db_ = std::make_unique<SqliteDb>(path_);
  openSchema(*db_);  // sqlite3's "file is not a database" arrives as an error naming the path
  // WAL: each commit is an append, so a killed process never damages committed rows; NORMAL
  // sync keeps that against process death (not power loss) without an fsync per step.
  SqliteStatement wal(*db_, "PRAGMA journal_mode = WAL");
  if (!wal.step() || wal.text(0) != "wal") throw std::runtime_error(db_->context() + ": cannot use WAL");
  db_->exec("PRAGMA synchronous = NORMAL");
  // Which episodes name a scene, for makeRoomForScene (an index, not a schema change: a file
  // without it reads the same, and gets it here).
  db_->exec("CREATE INDEX IF NOT EXISTS episodes_by_scene ON episodes "
            "(json_extract(view_json, '$.labels.scene_id'))");
}

ServerStore::~ServerStore() = default;

// --- scenes

void ServerStore::putScene(const SceneRecord& record) {
  std::lock_guard lock(mutex_);
  SqliteStatement(*db_, "INSERT OR REPLACE INTO scenes VALUES (?1, ?2, ?3, ?4, ?5)")
      .bind(1, record.id)
      .bind(2, static_cast<std::int64_t>(idNumber(record.id, "scene-")))
      .bind(3, record.kind)
      .bind(4, static_cast<std::int64_t>(record.seed))
      .bind(5, dumpJson(record.scene))
      .run();
}

std::optional<SceneRecord> ServerStore::scene(const std::string& id) const {
  std::lock_guard lock(mutex_);
  SqliteStatement st(*db_, "SELECT kind, seed, scene_json FROM scenes WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return SceneRecord{id, st.text(0), static_cast<std::uint64_t>(st.integer(1)),
                     parseStored(st.text(2), *db_, "scene " + id)};
}

std::uint64_t ServerStore::lastSceneNumber() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::uint64_t>(db_->scalar("SELECT coalesce(max(seq), 0) FROM scenes"));
}

std::size_t ServerStore::sceneCount() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(db_->scalar("SELECT count(*) FROM scenes"));
}

bool ServerStore::makeRoomForScene(std::size_t max_scenes) {
  std::lock_guard lock(mutex_);
  const auto count = static_cast<std::size_t>(db_->scalar("SELECT count(*) FROM scenes"));
  if (count < max_scenes) return true;
  SqliteStatement(*db_,
                  "DELETE FROM scenes WHERE id IN (SELECT s.id FROM scenes s WHERE NOT EXISTS "
                  "(SELECT 1 FROM episodes e WHERE json_extract(e.view_json, '$.labels.scene_id') "
                  "= s.id) ORDER BY s.seq LIMIT ?1)")
      .bind(1, static_cast<std::int64_t>(count - max_scenes + 1))
      .run();
  return db_->changes() == static_cast<std::int64_t>(count - max_scenes + 1);
}

// --- episodes

void ServerStore::onEpisodeEvent(const EpisodeEvent& event) noexcept {
  try {
    write(event);
  } catch (const std::exception& e) {
    ++write_errors_;
    std::cerr << "actpermoma-server: could not store " << event.id << ": " << e.what() << std::endl;
  }
}

void ServerStore::write(const EpisodeEvent& event) {
  std::lock_guard lock(mutex_);
  SqliteTransaction tx(*db_);
  using Kind = EpisodeEvent::Kind;
  if (event.kind == Kind::Removed) {
    SqliteStatement(*db_, "DELETE FROM steps WHERE episode_id = ?1").bind(1, event.id).run();
    SqliteStatement(*db_, "DELETE FROM episodes WHERE id = ?1").bind(1, event.id).run();
  } else if (event.kind == Kind::Created) {
    SqliteStatement(*db_, "INSERT OR REPLACE INTO episodes VALUES (?1, ?2, ?3, 0, ?4, ?5)")
        .bind(1, event.id)
        .bind(2, static_cast<std::int64_t>(idNumber(event.id, "episode-")))
        .bind(3, event.view.at("status").get<std::string>())
        .bind(4, dumpJson(event.view))
        .bind(5, dumpJson(event.request))
        .run();
  } else {
    if (event.kind == Kind::Stepped && event.snapshot)
      SqliteStatement(*db_, "INSERT OR REPLACE INTO steps VALUES (?1, ?2, ?3)")
          .bind(1, event.id)
          .bind(2, static_cast<std::int64_t>(event.step_index))
          .bind(3, *event.snapshot)
          .run();
    SqliteStatement(*db_, "UPDATE episodes SET status = ?2, steps = ?3, view_json = ?4 WHERE id = ?1")
        .bind(1, event.id)
        .bind(2, event.view.at("status").get<std::string>())
        .bind(3, event.view.value("steps", std::int64_t{0}))
        .bind(4, dumpJson(event.view))
        .run();
  }
  tx.commit();
}

std::optional<nlohmann::json> ServerStore::episodeView(const std::string& id,
                                                       bool with_snapshot) const {
  std::lock_guard lock(mutex_);
  SqliteStatement st(*db_, "SELECT view_json FROM episodes WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  nlohmann::json view = parseStored(st.text(0), *db_, "episode " + id);
  if (with_snapshot) {
    SqliteStatement last(*db_,
                         "SELECT snapshot_json FROM steps WHERE episode_id = ?1 ORDER BY idx DESC LIMIT 1");
    last.bind(1, id);
    view["last_snapshot"] = last.step() ? parseStored(last.text(0), *db_, "a step of " + id)
                                        : nlohmann::json();
  }
  return view;
}

std::optional<std::string> ServerStore::episodeViewText(const std::string& id) const {
  std::lock_guard lock(mutex_);
  SqliteStatement st(*db_, "SELECT view_json FROM episodes WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  std::string view = st.text(0);
  SqliteStatement last(*db_,
                       "SELECT snapshot_json FROM steps WHERE episode_id = ?1 ORDER BY idx DESC LIMIT 1");
  last.bind(1, id);
  if (!last.step()) return withLastSnapshot(std::move(view), nullptr);
  const std::string snapshot = last.text(0);
  return withLastSnapshot(std::move(view), &snapshot);
}

std::optional<EpisodeLog> ServerStore::episodeLog(const std::string& id) const {
  std::lock_guard lock(mutex_);
  SqliteStatement req(*db_, "SELECT request_json, view_json FROM episodes WHERE id = ?1");
  req.bind(1, id);
  if (!req.step()) return std::nullopt;
  EpisodeLog log{parseStored(req.text(0), *db_, "the request of " + id),
                 parseStored(req.text(1), *db_, "episode " + id).value("result", nlohmann::json()),
                 {}};
  SqliteStatement st(*db_, "SELECT snapshot_json FROM steps WHERE episode_id = ?1 ORDER BY idx");
  st.bind(1, id);
  while (st.step()) log.snapshots.push_back(std::make_shared<const std::string>(st.text(0)));
  return log;
}

std::optional<std::string> ServerStore::episodeSteps(const std::string& id) const {
  const auto log = episodeLog(id);
  if (!log) return std::nullopt;
  return snapshotsArray(log->snapshots);
}

nlohmann::json ServerStore::listEpisodes(const EpisodeFilter& filter, std::size_t offset,
                                         std::size_t limit) const {
  // SQLite's JSON functions read the labels and the outcome out of the stored view.
  static const std::string kWhere =
      " WHERE (?1 = '' OR status = ?1)"
      " AND (?2 = '' OR json_extract(view_json, '$.labels.policy') = ?2)"
      " AND (?3 = '' OR json_extract(view_json, '$.labels.scene_kind') = ?3)"
      " AND (?4 = '' OR json_extract(view_json, '$.result.outcome') = ?4)";
  const auto bindFilter = [&filter](SqliteStatement& st) {
    st.bind(1, filter.status).bind(2, filter.policy).bind(3, filter.scene_kind).bind(4, filter.outcome);
  };
  std::lock_guard lock(mutex_);
  SqliteStatement count(*db_, "SELECT count(*) FROM episodes" + kWhere);
  bindFilter(count);
  count.step();
  const std::int64_t total = count.integer(0);
  SqliteStatement st(*db_, "SELECT view_json FROM episodes" + kWhere + " ORDER BY seq DESC LIMIT ?5 OFFSET ?6");
  bindFilter(st);
  st.bind(5, static_cast<std::int64_t>(limit)).bind(6, static_cast<std::int64_t>(offset));
  nlohmann::json page = nlohmann::json::array();
  while (st.step()) page.push_back(parseStored(st.text(0), *db_, "an episode"));
  return {{"total", total}, {"offset", offset}, {"episodes", page}};
}

bool ServerStore::removeEpisode(const std::string& id) {
  std::lock_guard lock(mutex_);
  SqliteTransaction tx(*db_);
  SqliteStatement(*db_, "DELETE FROM steps WHERE episode_id = ?1").bind(1, id).run();
  SqliteStatement(*db_, "DELETE FROM episodes WHERE id = ?1").bind(1, id).run();
  const bool removed = db_->changes() > 0;
  tx.commit();
  return removed;
}

std::uint64_t ServerStore::lastEpisodeNumber() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::uint64_t>(db_->scalar("SELECT coalesce(max(seq), 0) FROM episodes"));
}

std::size_t ServerStore::endInterruptedEpisodes() {
  std::lock_guard lock(mutex_);
  SqliteTransaction tx(*db_);
  SqliteStatement st(*db_, std::string("SELECT id, view_json FROM episodes WHERE status IN ") +
                               kActiveStatuses);
  std::vector<std::pair<std::string, nlohmann::json>> rows;
  while (st.step()) rows.emplace_back(st.text(0), parseStored(st.text(1), *db_, "episode " + st.text(0)));
  for (auto& [id, view] : rows) {
    view["status"] = "error";
    view["error"] = "interrupted: the server stopped before the episode ended";
    SqliteStatement(*db_, "UPDATE episodes SET status = 'error', view_json = ?2 WHERE id = ?1")
        .bind(1, id)
        .bind(2, dumpJson(view))
        .run();
  }
  tx.commit();
  return rows.size();
}

// --- sweeps

void ServerStore::putSweep(const StoredSweep& sweep) {
  std::lock_guard lock(mutex_);
  SqliteStatement(*db_, "INSERT OR REPLACE INTO sweeps VALUES (?1, ?2, ?3, ?4, ?5)")
      .bind(1, sweep.id)
      .bind(2, static_cast<std::int64_t>(idNumber(sweep.id, "sweep-")))
      .bind(3, sweep.status)
      .bind(4, dumpJson(sweep.spec))
      .bind(5, dumpJson(sweep.progress))
      .run();
}

std::optional<StoredSweep> ServerStore::sweep(const std::string& id) const {
  for (StoredSweep& s : sweeps())
    if (s.id == id) return std::move(s);
  return std::nullopt;
}

std::vector<StoredSweep> ServerStore::sweeps() const {
  std::lock_guard lock(mutex_);
  SqliteStatement st(*db_, "SELECT id, status, spec_json, progress_json FROM sweeps ORDER BY seq");
  std::vector<StoredSweep> out;
  while (st.step())
    out.push_back({st.text(0), st.text(1), parseStored(st.text(2), *db_, "sweep " + st.text(0)),
                   parseStored(st.text(3), *db_, "sweep " + st.text(0))});
  return out;
}

std::uint64_t ServerStore::lastSweepNumber() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::uint64_t>(db_->scalar("SELECT coalesce(max(seq), 0) FROM sweeps"));
}

}  // namespace apm::server
