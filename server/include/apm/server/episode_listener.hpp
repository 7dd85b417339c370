#pragma once
// Told of every change to an episode: the server's database and its WebSocket hub listen.
// Called on the thread that made the change (an episode worker or a request's I/O thread), in
// order per episode (a step's event follows the previous step's), so it must be short and must
// not throw. A step's snapshot text is built once and shared by every listener.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::server {

struct EpisodeEvent {
  enum class Kind {
    Created,  // queued or paused; `request` holds what it runs (scene, target, policy, ...)
    Stepped,  // one more snapshot; `snapshot` is its JSON text, `step_index` its place
    Ended,    // finished, stopped or error: the view is final
    Removed,  // DELETE: forget it
  };
  Kind kind = Kind::Created;
  std::string id;
  nlohmann::json view;     // {id, status, manual, labels, steps, result, error?}; null for Removed
  nlohmann::json request;  // Created only
  std::shared_ptr<const std::string> snapshot;  // Stepped only
  std::size_t step_index = 0;                   // Stepped only
};

// What an episode ran and what it saw so far: enough to draw any of its steps again.
struct EpisodeLog {
  nlohmann::json request;  // toJson(EpisodeRequest): scene, target, policy, criterion, seed
  nlohmann::json result;   // the episode record so far (its config: camera, TSDF, ...)
  std::vector<std::shared_ptr<const std::string>> snapshots;  // JSON texts, in step order
};

// The snapshot texts as one JSON array's text (GET .../steps), spliced, not parsed again.
[[nodiscard]] inline std::string snapshotsArray(
    const std::vector<std::shared_ptr<const std::string>>& snapshots) {
  std::size_t size = 2;
  for (const auto& s : snapshots) size += s->size() + 1;
  std::string out;
  out.reserve(size);
  out += '[';
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    if (i > 0) out += ',';
    out += *snapshots[i];
  }
  out += ']';
  return out;
}

// A view's JSON text (an object) with "last_snapshot" added: the snapshot's text spliced in as it
// is (null when there is none), not parsed again.
[[nodiscard]] inline std::string withLastSnapshot(std::string view_text, const std::string* snapshot) {
  if (view_text.size() < 2 || view_text.back() != '}') return view_text;
  view_text.pop_back();
  view_text += view_text.size() > 1 ? ",\"last_snapshot\":" : "\"last_snapshot\":";
  view_text += snapshot ? *snapshot : std::string("null");
  view_text += '}';
  return view_text;
}

// Which episodes a list shows; an empty field matches every episode.
struct EpisodeFilter {
  std::string status;      // queued, running, paused, finished, stopped, error
  std::string policy;      // labels.policy
  std::string scene_kind;  // labels.scene_kind
  std::string outcome;     // result.outcome (success, abort, collided, ...)
  // Whether an episode's view {status, labels, result, ...} passes.
  [[nodiscard]] bool matches(const nlohmann::json& view) const;
};

class EpisodeListener {
 public:
  virtual ~EpisodeListener() = default;
  virtual void onEpisodeEvent(const EpisodeEvent& event) noexcept = 0;
};

}  // namespace apm::server
