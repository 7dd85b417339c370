#pragma once
// A scene source for the server tests: a deterministic JSON "scene" from (kind, seed).
#include <memory>

#include "apm/server/api.hpp"
#include "apm/server/scene_registry.hpp"

namespace apm::server::test {

struct FakeSceneSource final : SceneSource {
  std::vector<std::string> kinds() const override { return {"simple", "complex"}; }
  nlohmann::json generate(const std::string& kind, std::uint64_t seed) const override {
    return {{"kind", kind}, {"seed", seed}, {"objects", seed % 5}};
  }
};

inline ApiContext testContext(std::size_t max_scenes = 10000) {
  ApiContext c;
  c.info = {"9.9", "abc"};
  c.scenes = std::make_shared<SceneRegistry>(std::make_shared<FakeSceneSource>(), max_scenes);
  return c;
}

}  // namespace apm::server::test
