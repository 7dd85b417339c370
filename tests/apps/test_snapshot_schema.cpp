// Every snapshot of real simulator episodes, as the server keeps them (the episode loop over the
// simulated robot, stepped by the server's manager, each snapshot the JSON text io::toJson wrote),
// validates against schema/step_snapshot.schema.json, the schema the web UI's types come from:
// actpermoma and the baselines, simple and complex scenes, episodes that end in a grasp attempt
// and in an abort.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>

#include "../episode/episode_test_util.hpp"
#include "../support/json_schema_check.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/server/episode_manager.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

struct Case {
  std::string policy;
  sim::SceneKind kind;
  std::uint64_t seed;
};

std::shared_ptr<server::EpisodeManager> manager() {
  server::EpisodeManagerConfig config;
  config.max_active = 8;
  config.max_kept = 16;
  return std::make_shared<server::EpisodeManager>(
      std::make_shared<SimEpisodeBackend>([] {
        return std::shared_ptr<const experiments::EpisodeRunner>(&experiments::test::runner(),
                                                                 [](const experiments::EpisodeRunner*) {});
      }),
      config);
}

// Runs the case to its end (manual steps) and returns its log.
server::EpisodeLog run(server::EpisodeManager& episodes, const Case& c) {
  sim::SceneGenConfig scene = experiments::test::runner().config().scene;
  scene.kind = c.kind;
  scene.seed = c.seed;
  server::EpisodeRequest request;
  request.scene = sim::sceneToJson(sim::generateScene(scene));
  request.seed = c.seed;
  request.policy = c.policy;
  const std::string id = episodes.create(request, {}, /*manual=*/true)["id"].get<std::string>();
  for (int i = 0; i < 200; ++i)
    if (episodes.step(id)["status"] != "paused") break;
  return episodes.log(id);
}

TEST(SnapshotSchema, EverySnapshotOfRealEpisodesValidates) {
  const auto episodes = manager();
  const std::vector<Case> cases{{"actpermoma", sim::SceneKind::Simple, 1},
                                {"actpermoma", sim::SceneKind::Complex, 3},
                                {"naive", sim::SceneKind::Complex, 2},
                                {"random", sim::SceneKind::Simple, 4},
                                {"breyer", sim::SceneKind::Complex, 5}};
  std::map<std::string, int> last_decisions;  // kind of each episode's last decision
  std::set<std::string> abort_reasons;
  std::size_t attempts = 0;
  std::size_t checked = 0;
  for (const Case& c : cases) {
    const server::EpisodeLog log = run(*episodes, c);
    ASSERT_FALSE(log.snapshots.empty()) << c.policy;
    for (std::size_t k = 0; k < log.snapshots.size(); ++k) {
      const nlohmann::json snapshot = nlohmann::json::parse(*log.snapshots[k]);
      const auto errors = test::projectSchemas().errors(snapshot, "step_snapshot.schema.json");
      EXPECT_TRUE(errors.empty()) << c.policy << " " << sim::sceneKindName(c.kind) << " step " << k << ":\n"
                                  << test::joined(errors);
      ++checked;
      if (snapshot["decision"].contains("abort_reason"))
        abort_reasons.insert(snapshot["decision"]["abort_reason"].get<std::string>());
    }
    const nlohmann::json last = nlohmann::json::parse(*log.snapshots.back());
    ++last_decisions[last["decision"]["kind"].get<std::string>()];
    attempts += log.result["attempts"].size();
  }
  std::printf("%zu snapshots of %zu episodes checked; last decisions:", checked, cases.size());
  for (const auto& [kind, n] : last_decisions) std::printf(" %s %d", kind.c_str(), n);
  std::printf("; %zu grasp attempts; abort reasons:", attempts);
  for (const auto& r : abort_reasons) std::printf(" %s", r.c_str());
  std::printf("\n");
  // The optional parts of a decision were among them.
  EXPECT_GE(last_decisions["Grasp"], 1);
  EXPECT_GE(last_decisions["Abort"], 1);
  EXPECT_GE(attempts, 1u);
  EXPECT_FALSE(abort_reasons.empty());
}

}  // namespace
}  // namespace apm::app
