#include "apm/server/scene_registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "apm/server/api_error.hpp"
#include "apm/server/server_store.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {

nlohmann::json SceneRecord::toJson() const {
  return {{"id", id}, {"kind", kind}, {"seed", seed}, {"scene", scene}};
}

SceneRegistry::SceneRegistry(std::shared_ptr<const SceneSource> source, std::size_t max_scenes,
                             std::shared_ptr<ServerStore> store)
    : source_(std::move(source)), max_scenes_(max_scenes), store_(std::move(store)) {
  if (!source_) throw std::invalid_argument("SceneRegistry: no scene source");
  if (max_scenes_ < 1) throw std::invalid_argument("SceneRegistry: max_scenes must be >= 1");
  if (store_) next_id_ = store_->lastSceneNumber() + 1;
}

SceneRecord SceneRegistry::generate(const std::string& kind, std::uint64_t seed,
                                    const std::string& kind_field) const {
  const auto kinds = source_->kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    std::string list;
    for (const auto& k : kinds) list.append(list.empty() ? "" : ", ").append(k);
    throw ApiError(422, "out_of_range",
                   kind_field + " must be one of " + list + " (got '" + echoText(kind) + "')",
                   kind_field);
  }
  return {"", kind, seed, source_->generate(kind, seed)};
}

SceneRecord SceneRegistry::add(SceneRecord record) {
  const auto full = [this] {
    return ApiError(429, "too_many_scenes",
                    "the server holds " + std::to_string(max_scenes_) +
                        " scenes, each named by an episode; remove episodes first");
  };
  std::lock_guard lock(mutex_);
  if (store_) {
    if (!store_->makeRoomForScene(max_scenes_)) throw full();
    record.id = "scene-" + std::to_string(next_id_++);
    store_->putScene(record);
    return record;
  }
  if (scenes_.size() >= max_scenes_) {
    const auto unnamed = std::find_if(scenes_.begin(), scenes_.end(), [this](const auto& entry) {
      return !in_use_ || !in_use_(entry.second.id);
    });
    if (unnamed == scenes_.end()) throw full();
    scenes_.erase(unnamed);
  }
  const std::uint64_t number = next_id_++;
  record.id = "scene-" + std::to_string(number);
  scenes_[number] = record;
  return record;
}

SceneRecord SceneRegistry::create(const std::string& kind, std::uint64_t seed) {
  return add(generate(kind, seed));
}

std::optional<SceneRecord> SceneRegistry::find(const std::string& id) const {
  if (store_) return store_->scene(id);
  std::lock_guard lock(mutex_);
  const auto it = scenes_.find(idNumber(id, "scene-"));
  if (it == scenes_.end() || it->second.id != id) return std::nullopt;
  return it->second;
}

void SceneRegistry::setInUse(std::function<bool(const std::string&)> in_use) {
  std::lock_guard lock(mutex_);
  in_use_ = std::move(in_use);
}

std::size_t SceneRegistry::size() const {
  if (store_) return store_->sceneCount();
  std::lock_guard lock(mutex_);
  return scenes_.size();
}

}  // namespace apm::server
