#pragma once
// A scene source and an episode backend for the server tests: deterministic JSON "scenes" from
// (kind, seed), and episodes that end after a set number of steps.
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "apm/server/api.hpp"
#include "apm/server/scene_registry.hpp"

namespace apm::server::test {

struct FakeSceneSource final : SceneSource {
  std::vector<std::string> kinds() const override { return {"simple", "complex"}; }
  nlohmann::json generate(const std::string& kind, std::uint64_t seed) const override {
    return {{"kind", kind}, {"seed", seed}, {"objects", seed % 5}};
  }
};

// Episodes that end after `steps` steps (each taking step_ms), recording what they were given.
struct FakeEpisodeHandle final : EpisodeHandle {
  FakeEpisodeHandle(EpisodeRequest r, int steps, int ms_per_step)
      : request(std::move(r)), steps_to_end(steps), step_ms(ms_per_step) {}
  bool step() override {
    if (finished()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
    ++taken;
    return true;
  }
  void stop() override { halted = true; }
  bool finished() const override { return halted || taken >= steps_to_end; }
  bool stoppedByUser() const override { return halted.load(); }
  nlohmann::json result() const override {
    return {{"policy", request.policy}, {"steps", taken.load()},
            {"outcome", halted ? "abort" : taken >= steps_to_end ? "success" : "abort"}};
  }
  nlohmann::json lastSnapshot() const override {
    return taken == 0 ? nlohmann::json() : nlohmann::json{{"step", taken - 1}};
  }
  EpisodeRequest request;
  int steps_to_end;
  int step_ms;
  std::atomic<int> taken{0};
  std::atomic<bool> halted{false};
};

struct FakeEpisodeBackend final : EpisodeBackend {
  int steps = 3;
  int step_ms = 1;
  std::vector<std::string> policies() const override { return {"actpermoma", "naive"}; }
  nlohmann::json defaults() const override {
    const nlohmann::json q{{"path", "q"}, {"type", "number"}, {"default", 0.5}, {"min", 0},
                           {"max", 1}, {"unit", ""}, {"description", "a quality"}};
    return {{"policies", {{"actpermoma", {{"params", {q}}}}, {"naive", {{"params", nlohmann::json::array()}}}}},
            {"criteria", {{{"name", "reference"}, {"description", "the fake's"}}}},
            {"judge", {{"params", nlohmann::json::array()}}}};
  }
  std::unique_ptr<EpisodeHandle> open(const EpisodeRequest& r) const override {
    return std::make_unique<FakeEpisodeHandle>(r, steps, step_ms);
  }
};

inline ApiContext testContext(std::size_t max_scenes = 10000, int steps = 3, int step_ms = 1,
                              EpisodeManagerConfig episodes = {}) {
  ApiContext c;
  c.info = {"9.9", "abc"};
  c.scenes = std::make_shared<SceneRegistry>(std::make_shared<FakeSceneSource>(), max_scenes);
  auto backend = std::make_shared<FakeEpisodeBackend>();
  backend->steps = steps;
  backend->step_ms = step_ms;
  c.episodes = std::make_shared<EpisodeManager>(backend, episodes);
  // As the server wires it: a scene an episode names is kept when making room.
  c.scenes->setInUse([weak = std::weak_ptr<EpisodeManager>(c.episodes)](const std::string& id) {
    const auto m = weak.lock();
    return m && m->usesScene(id);
  });
  return c;
}

}  // namespace apm::server::test
