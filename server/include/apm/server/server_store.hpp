#pragma once
// The server's database: one SQLite file holding its scenes, its episodes with every step's
// snapshot, and its sweeps, so that a restart (or a kill -9) loses nothing that was committed.
// It listens to the episode manager: each event is one transaction in WAL mode (a killed process
// leaves every committed step intact and no half-written one). Thread-safe: one connection behind
// a mutex; a step's row takes well under a millisecond against a planning step's several.
//
// A file that is not a SQLite database, or one of another program or schema version, is refused
// with an error naming the path, and left untouched.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/episode_listener.hpp"
#include "apm/server/scene_registry.hpp"

namespace apm::server {

class SqliteDb;

struct StoredSweep {
  std::string id;
  std::string status;
  nlohmann::json spec;
  nlohmann::json progress;
};

class ServerStore : public EpisodeListener {
 public:
  static constexpr std::int64_t kApplicationId = 0x41504d53;  // "APMS" in PRAGMA application_id
  static constexpr std::int64_t kSchemaVersion = 1;

  // Creates the file (and its folder) when missing. Throws std::runtime_error naming the path.
  explicit ServerStore(const std::filesystem::path& path);
  ~ServerStore() override;
  ServerStore(const ServerStore&) = delete;
  ServerStore& operator=(const ServerStore&) = delete;

  // --- scenes ("scene-N")
  void putScene(const SceneRecord& record);
  [[nodiscard]] std::optional<SceneRecord> scene(const std::string& id) const;
  [[nodiscard]] std::uint64_t lastSceneNumber() const;
  [[nodiscard]] std::size_t sceneCount() const;
  // Deletes the oldest scenes no stored episode names (labels.scene_id) until fewer than
  // max_scenes are left; false when that cannot be done.
  bool makeRoomForScene(std::size_t max_scenes);

  // --- episodes ("episode-N"), written through onEpisodeEvent
  void onEpisodeEvent(const EpisodeEvent& event) noexcept override;
  // {id, status, manual, labels, steps, result, error?} (+ last_snapshot when asked).
  [[nodiscard]] std::optional<nlohmann::json> episodeView(const std::string& id,
                                                          bool with_snapshot) const;
  // The view with its last snapshot as JSON text, the snapshot spliced in as stored.
  [[nodiscard]] std::optional<std::string> episodeViewText(const std::string& id) const;
  // Every snapshot as a JSON array's text.
  [[nodiscard]] std::optional<std::string> episodeSteps(const std::string& id) const;
  [[nodiscard]] std::optional<EpisodeLog> episodeLog(const std::string& id) const;
  // Newest first, without snapshots: {total, offset, episodes}.
  [[nodiscard]] nlohmann::json listEpisodes(const EpisodeFilter& filter, std::size_t offset,
                                            std::size_t limit) const;
  bool removeEpisode(const std::string& id);
  [[nodiscard]] std::uint64_t lastEpisodeNumber() const;
  // Episodes a previous process left queued, running or paused end as "error" (their robot and
  // planner are gone); returns how many.
  std::size_t endInterruptedEpisodes();

  // --- sweeps ("sweep-N")
  void putSweep(const StoredSweep& sweep);
  [[nodiscard]] std::optional<StoredSweep> sweep(const std::string& id) const;
  [[nodiscard]] std::vector<StoredSweep> sweeps() const;  // oldest first
  [[nodiscard]] std::uint64_t lastSweepNumber() const;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // Events that could not be written (each also printed to stderr): a full disk must not take the
  // planner down, but it must be visible (GET /api/health reports it).
  [[nodiscard]] std::size_t writeErrors() const { return write_errors_.load(); }

 private:
  void write(const EpisodeEvent& event);
  std::filesystem::path path_;
  std::unique_ptr<SqliteDb> db_;
  mutable std::mutex mutex_;
  std::atomic<std::size_t> write_errors_{0};
};

// "episode-12" -> 12; 0 when the id has another form.
[[nodiscard]] std::uint64_t idNumber(const std::string& id, const std::string& prefix);

}  // namespace apm::server
