#pragma once
// The results database: one SQLite file, one row per finished episode (every EpisodeResult field,
// the spec as columns, its cell label and the key of the sweep that produced it).
// UNIQUE(cell_label, scene_kind, seed) keeps a result from being stored twice, so a sweep resumes
// by skipping what is there. Each insert() is one transaction in WAL mode: a process killed at any
// point leaves every committed row intact and no partial batch.
// Thread-safe: one connection behind a mutex (episodes take seconds, a row takes microseconds).
//
// Opening a file that is not a SQLite database, or one of another schema version
// (PRAGMA user_version) or without our table, throws std::runtime_error naming the path and
// leaves the file untouched. A file of schema version 2 or 3 is upgraded in place on opening, in
// one transaction: version 2 had no detector column (its rows get 'geometric', the only one it
// knew); versions 2 and 3 had no setup (episode_setup.hpp), and their rows get the setup they ran
// with as explicit overrides of the reference preset (their complex_hard was our occluder scene,
// now complex_occluded; ActPerMoMa refused top grasps, the baselines did not; baselines ranked by
// the reachability map; ActPerMoMa checked executability), so their labels change and a new
// sweep never takes them for its own episodes.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apm/experiments/episode_result.hpp"

struct sqlite3;

namespace apm::experiments {

// insert() found a row with the same (cell label, scene kind, seed); nothing of the batch was kept.
class DuplicateEpisodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Unset fields match everything.
struct ResultFilter {
  std::optional<std::string> policy;
  std::optional<std::string> cell_label;
  std::optional<sim::SceneKind> scene_kind;
  std::optional<std::string> sweep_key;
};

class ResultStore {
 public:
  // 2: criterion and attempts; 3: detector; 4: preset and setup; 5: grasp choice and table check (older files
  // are upgraded when opened).
  static constexpr int kSchemaVersion = 5;
  enum class Open { CreateIfMissing, ExistingOnly };

  explicit ResultStore(const std::filesystem::path& path, Open mode = Open::CreateIfMissing);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  // All or nothing, one transaction. Throws DuplicateEpisodeError if any result is already
  // stored (or given twice), std::invalid_argument if one fails validateEpisodeResult,
  // std::runtime_error for a database error.
  void insert(const std::vector<EpisodeResult>& results, const std::string& sweep_key = "");
  void insert(const EpisodeResult& result, const std::string& sweep_key = "");

  // Matched by (cell label, scene kind, seed), the UNIQUE key.
  [[nodiscard]] bool contains(const EpisodeSpec& spec) const;
  [[nodiscard]] std::size_t size() const;
  // Sorted by scene kind, cell label, seed: the same order whatever the insertion order was.
  [[nodiscard]] std::vector<EpisodeResult> all() const;
  [[nodiscard]] std::vector<EpisodeResult> query(const ResultFilter& filter) const;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
};

}  // namespace apm::experiments
