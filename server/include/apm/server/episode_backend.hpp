#pragma once
// What the server asks of whatever runs episodes: apps/ gives it the episode loop over the
// simulator's robot port; a real robot's adapter gives it the same loop over its own port.
// Episodes and their snapshots travel as JSON (the episode log's schema).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::server {

class EpisodeHandle {
 public:
  virtual ~EpisodeHandle() = default;
  // One planning step; false once the episode has ended. Called from one thread at a time.
  virtual bool step() = 0;
  // Thread-safe: halts the robot; the episode ends before its next command.
  virtual void stop() = 0;
  [[nodiscard]] virtual bool finished() const = 0;
  [[nodiscard]] virtual bool stoppedByUser() const = 0;
  // The episode record so far (final once finished): spec, outcome, metrics, attempts, config.
  [[nodiscard]] virtual nlohmann::json result() const = 0;
  // The last step's snapshot; null before the first step.
  [[nodiscard]] virtual nlohmann::json lastSnapshot() const = 0;
};

// A rough target box in the world frame (metres), as a user draws it.
struct TargetBox {
  std::array<double, 3> min_m{};
  std::array<double, 3> max_m{};
};

// A point a user clicked in the world frame (metres): the object under it becomes the target.
struct TargetPoint {
  std::array<double, 3> point_m{};
};

using UserTarget = std::variant<TargetBox, TargetPoint>;

struct EpisodeRequest {
  nlohmann::json scene;              // the scene file format
  std::optional<UserTarget> target;  // replaces the scene's rough target (and picks the object)
  std::string policy = "actpermoma";
  std::string criterion = "reference";
  // How the episode is set up (the backend's presets, GET /api/defaults): the server's episodes
  // serve a real robot unless asked for the authors' experiment ("reference").
  std::string preset = "robot";
  // Overrides of the preset's setup; unset keeps the preset's. The backend checks the names,
  // naming the field.
  std::optional<std::string> grasp_rule;
  std::optional<std::string> baseline_arms;
  std::optional<bool> exec_check;
  std::uint64_t seed = 0;            // drives the policy's and the grasp's random streams
  // Overrides of the policy's parameters, nested as in its config JSON (see defaults()); the
  // backend checks them, naming "params.<path>". Empty: the policy's defaults.
  nlohmann::json params = nlohmann::json::object();
  // Overrides of the success judge's parameters, the same way ("judge.<path>").
  nlohmann::json judge = nlohmann::json::object();
};

// The request as stored and replayed: {scene, target?, policy, criterion, preset, grasp_rule?,
// baseline_arms?, exec_check?, seed, params?, judge?} (target as {min_m, max_m} or {point_m};
// the setup's overrides when set, params and judge only when they override something).
[[nodiscard]] nlohmann::json toJson(const EpisodeRequest& request);

class EpisodeBackend {
 public:
  virtual ~EpisodeBackend() = default;
  [[nodiscard]] virtual std::vector<std::string> policies() const = 0;
  // What a request may set, for GET /api/defaults: {"description", "policies": {name: {"config",
  // "params": [parameter], "fixed": [{path, reason}]}}, "criteria": [{name, description}],
  // "judge": {"config", "params": [parameter], "description"}}; it may add "presets": [{name,
  // description, setups: {scene kind: setup}}], "default_sweep_presets" and the setup's override
  // values ("grasp_rules", "baseline_arms": [{name, description}]). config is the full
  // configuration an episode runs with; a parameter is {path, type ("number" | "integer" |
  // "boolean" | "string"), default, min?, max?, min_exclusive?, max_exclusive?, min_by?, max_by?,
  // values?, unit, description}; path is dotted, as nested in params or judge. The default:
  // every policy, nothing settable.
  [[nodiscard]] virtual nlohmann::json defaults() const;
  // Throws ApiError (400 or 422 naming the field) for a request it cannot run: an unknown field
  // of params or judge, a value out of its range or refused by the configuration's validation,
  // an unknown preset or setup value (422 naming "preset", "grasp_rule", ...).
  [[nodiscard]] virtual std::unique_ptr<EpisodeHandle> open(const EpisodeRequest& request) const = 0;
};

}  // namespace apm::server
