#pragma once
// The scenes a client created, by id ("scene-1", "scene-2", ...). Thread-safe. Scenes are pure
// functions of (kind, seed), so a record is small. With a store they live in the database (and
// survive a restart); without one, in memory up to a cap.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/server/scene_source.hpp"

namespace apm::server {

class ServerStore;

struct SceneRecord {
  std::string id;
  std::string kind;
  std::uint64_t seed = 0;
  nlohmann::json scene;
  [[nodiscard]] nlohmann::json toJson() const;
};

class SceneRegistry {
 public:
  // max_scenes: past it, create() throws ApiError 429 (in memory only; a store has no cap).
  SceneRegistry(std::shared_ptr<const SceneSource> source, std::size_t max_scenes = 10000,
                std::shared_ptr<ServerStore> store = nullptr);
  // Validates kind (422 naming "kind") and generates; returns the stored record.
  SceneRecord create(const std::string& kind, std::uint64_t seed);
  [[nodiscard]] std::optional<SceneRecord> find(const std::string& id) const;
  [[nodiscard]] const SceneSource& source() const { return *source_; }

 private:
  std::shared_ptr<const SceneSource> source_;
  std::size_t max_scenes_;
  std::shared_ptr<ServerStore> store_;
  mutable std::mutex mutex_;
  std::map<std::string, SceneRecord> scenes_;
  std::uint64_t next_id_ = 1;
};

}  // namespace apm::server
