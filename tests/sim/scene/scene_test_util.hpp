#pragma once
// Scenes shared by the scene tests: 200 seeds per kind, generated once per test binary.
#include <chrono>
#include <cstdio>
#include <map>
#include <vector>

#include "apm/sim/scene_generator.hpp"

namespace apm::sim::test {

inline constexpr int kSeeds = 200;

inline const std::vector<Scene>& scenesOf(SceneKind kind) {
  static std::map<SceneKind, std::vector<Scene>> cache;
  auto it = cache.find(kind);
  if (it != cache.end()) return it->second;
  std::vector<Scene> scenes;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < kSeeds; ++s) {
    SceneGenConfig cfg;
    cfg.kind = kind;
    cfg.seed = static_cast<std::uint64_t>(1000 + s);
    scenes.push_back(generateScene(cfg));
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing ] %d %s scenes generated in %.1f ms (%.2f ms each)\n", kSeeds,
              sceneKindName(kind), ms, ms / kSeeds);
  return cache.emplace(kind, std::move(scenes)).first->second;
}

}  // namespace apm::sim::test
