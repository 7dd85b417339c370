#pragma once
// Where the server's scenes come from: the internal simulator's generator in actpermoma-server,
// behind this interface so server/ never includes the simulator. Scenes travel as JSON (the
// scene file format: table, objects with their poses, obstacles, target, rough target box).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::server {

class SceneSource {
 public:
  virtual ~SceneSource() = default;
  // The scene kinds generate() accepts, e.g. "simple", "complex", "complex_hard".
  [[nodiscard]] virtual std::vector<std::string> kinds() const = 0;
  // The same (kind, seed) gives the same scene. kind is one of kinds().
  [[nodiscard]] virtual nlohmann::json generate(const std::string& kind, std::uint64_t seed) const = 0;
};

}  // namespace apm::server
