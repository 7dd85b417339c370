#include "apm/server/scene_registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "apm/server/api_error.hpp"
#include "apm/server/server_store.hpp"

namespace apm::server {

nlohmann::json SceneRecord::toJson() const {
  return {{"id", id}, {"kind", kind}, {"seed", seed}, {"scene", scene}};
}

SceneRegistry::SceneRegistry(std::shared_ptr<const SceneSource> source, std::size_t max_scenes,
                             std::shared_ptr<ServerStore> store)
    : source_(std::move(source)), max_scenes_(max_scenes), store_(std::move(store)) {
  if (!source_) throw std::invalid_argument("SceneRegistry: no scene source");
  if (store_) next_id_ = store_->lastSceneNumber() + 1;
}

SceneRecord SceneRegistry::create(const std::string& kind, std::uint64_t seed) {
  const auto kinds = source_->kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    std::string list;
    for (const auto& k : kinds) list.append(list.empty() ? "" : ", ").append(k);
    throw ApiError(422, "out_of_range", "kind must be one of " + list + " (got '" + kind + "')",
                   "kind");
  }
  SceneRecord record{"", kind, seed, source_->generate(kind, seed)};
  std::lock_guard lock(mutex_);
  if (store_) {
    record.id = "scene-" + std::to_string(next_id_++);
    store_->putScene(record);
    return record;
  }
  if (scenes_.size() >= max_scenes_)
    throw ApiError(429, "too_many_scenes",
                   "the server holds " + std::to_string(max_scenes_) + " scenes already");
  record.id = "scene-" + std::to_string(next_id_++);
  scenes_[record.id] = record;
  return record;
}

std::optional<SceneRecord> SceneRegistry::find(const std::string& id) const {
  if (store_) return store_->scene(id);
  std::lock_guard lock(mutex_);
  const auto it = scenes_.find(id);
  if (it == scenes_.end()) return std::nullopt;
  return it->second;
}

}  // namespace apm::server
