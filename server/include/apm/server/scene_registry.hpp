#pragma once
// The scenes a client created, by id ("scene-1", "scene-2", ...). Thread-safe. Scenes are pure
// functions of (kind, seed), so a record is small. With a store they live in the database (and
// survive a restart); without one, in memory. Either way at most max_scenes are kept: past it,
// the oldest one no episode names (labels.scene_id) goes; when every one is named, a new scene
// is refused with 429. A scene is generated first and stored only once the request that made it
// is accepted (an episode refused with 429 leaves none behind).
#include <cstddef>
#include <cstdint>
#include <functional>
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
  std::string id;  // empty until stored
  std::string kind;
  std::uint64_t seed = 0;
  nlohmann::json scene;
  [[nodiscard]] nlohmann::json toJson() const;
};

class SceneRegistry {
 public:
  SceneRegistry(std::shared_ptr<const SceneSource> source, std::size_t max_scenes = 10000,
                std::shared_ptr<ServerStore> store = nullptr);
  // Validates kind (422 naming `kind_field`: "kind", or "scene.kind" inside an episode's
  // request) and generates the scene; stores nothing.
  [[nodiscard]] SceneRecord generate(const std::string& kind, std::uint64_t seed,
                                     const std::string& kind_field = "kind") const;
  // Stores a generated scene under the next id, making room as above; returns it with its id.
  SceneRecord add(SceneRecord record);
  // generate() then add().
  SceneRecord create(const std::string& kind, std::uint64_t seed);
  [[nodiscard]] std::optional<SceneRecord> find(const std::string& id) const;
  [[nodiscard]] const SceneSource& source() const { return *source_; }
  // Without a store: which scenes are named by an episode still in memory (kept when making
  // room). Set before serving; the default names none.
  void setInUse(std::function<bool(const std::string& scene_id)> in_use);
  // How many scenes are kept (in the store, or in memory).
  [[nodiscard]] std::size_t size() const;

 private:
  std::shared_ptr<const SceneSource> source_;
  std::size_t max_scenes_;
  std::shared_ptr<ServerStore> store_;
  std::function<bool(const std::string&)> in_use_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, SceneRecord> scenes_;  // by number: the oldest first
  std::uint64_t next_id_ = 1;
};

}  // namespace apm::server
