#pragma once
// The server's scenes from the internal simulator's generator (the reference's set-up by default).
#include "apm/server/scene_source.hpp"
#include "apm/sim/scene_gen_config.hpp"

namespace apm::app {

class SimSceneSource final : public server::SceneSource {
 public:
  // Every field but kind and seed, which come from each request.
  explicit SimSceneSource(sim::SceneGenConfig base = {}) : base_(std::move(base)) {}
  [[nodiscard]] std::vector<std::string> kinds() const override;
  [[nodiscard]] nlohmann::json generate(const std::string& kind, std::uint64_t seed) const override;

 private:
  sim::SceneGenConfig base_;
};

}  // namespace apm::app
