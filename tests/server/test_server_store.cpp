// The server's database: episodes (with every step), scenes and sweeps survive the process; ids
// continue; episodes a dead process left running end as errors; foreign files are refused and
// left untouched.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <sqlite3.h>

#include "apm/server/api_error.hpp"
#include "apm/server/episode_manager.hpp"
#include "apm/server/scene_registry.hpp"
#include "apm/server/server_store.hpp"
#include "fake_backends.hpp"
#include "../experiments/temp_dir.hpp"

namespace apm::server {
namespace {

std::shared_ptr<test::FakeEpisodeBackend> backend(int steps) {
  auto b = std::make_shared<test::FakeEpisodeBackend>();
  b->steps = steps;
  return b;
}

EpisodeManagerConfig withStore(std::shared_ptr<ServerStore> store) {
  EpisodeManagerConfig c;
  c.store = std::move(store);
  return c;
}

EpisodeRequest requestOn(std::uint64_t seed) {
  EpisodeRequest r;
  r.scene = {{"kind", "simple"}, {"seed", seed}};
  r.policy = "naive";
  r.seed = seed;
  return r;
}

nlohmann::json waitEnded(const EpisodeManager& m, const std::string& id) {
  nlohmann::json v;
  for (int i = 0; i < 2000; ++i) {
    v = m.get(id);
    if (v["status"] != "queued" && v["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return v;
}

std::string fileText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int status(const std::function<void()>& f) {
  try {
    f();
  } catch (const ApiError& e) {
    return e.status();
  }
  return 0;
}

TEST(ServerStore, FinishedEpisodesWithTheirStepsSurviveTheProcess) {
  apm::test::TempDir dir;
  const auto path = dir / "server.sqlite";
  nlohmann::json view;
  std::string steps;
  {
    EpisodeManager m(backend(4), withStore(std::make_shared<ServerStore>(path)));
    const std::string id = m.create(requestOn(3), {{"policy", "naive"}}, false)["id"];
    EXPECT_EQ(id, "episode-1");
    view = waitEnded(m, id);
    steps = m.steps(id);
  }
  EXPECT_EQ(view["status"], "finished");
  EpisodeManager again(backend(4), withStore(std::make_shared<ServerStore>(path)));
  nlohmann::json stored = again.get("episode-1");
  EXPECT_EQ(stored["last_snapshot"], view["last_snapshot"]);
  stored.erase("last_snapshot");
  view.erase("last_snapshot");
  EXPECT_EQ(stored, view);
  EXPECT_EQ(again.steps("episode-1"), steps);
  EXPECT_EQ(nlohmann::json::parse(steps).size(), 4U);
  const EpisodeLog log = again.log("episode-1");
  EXPECT_EQ(log.request["scene"]["seed"], 3);
  EXPECT_EQ(log.snapshots.size(), 4U);
  // Ended: not steppable, not stoppable; ids go on after the stored ones.
  EXPECT_EQ(status([&] { (void)again.stop("episode-1"); }), 409);
  EXPECT_EQ(status([&] { (void)again.step("episode-1"); }), 409);
  EXPECT_EQ(again.create(requestOn(4), {}, true)["id"], "episode-2");
  const auto list = again.list({}, 0, 10);
  EXPECT_EQ(list["total"], 2);
  EXPECT_EQ(list["episodes"][0]["id"], "episode-2");
  EXPECT_EQ(again.list({"finished", "", "", ""}, 0, 10)["total"], 1);
}

TEST(ServerStore, ListsFilterByStatusPolicySceneKindAndOutcomeInMemoryAndStored) {
  apm::test::TempDir dir;
  const auto filterCounts = [](const EpisodeManager& m) {
    return std::vector<nlohmann::json>{
        m.list({}, 0, 10)["total"],
        m.list({"finished", "", "", ""}, 0, 10)["total"],
        m.list({"", "naive", "", ""}, 0, 10)["total"],
        m.list({"", "", "complex", ""}, 0, 10)["total"],
        m.list({"", "", "", "success"}, 0, 10)["total"],
        m.list({"", "naive", "complex", "success"}, 0, 10)["total"],
        m.list({"paused", "actpermoma", "", ""}, 0, 10)["total"]};
  };
  const auto fill = [](EpisodeManager& m) {
    const auto labels = [](const char* policy, const char* kind) {
      return nlohmann::json{{"policy", policy}, {"scene_kind", kind}};
    };
    waitEnded(m, m.create(requestOn(1), labels("naive", "simple"), false)["id"]);
    waitEnded(m, m.create(requestOn(2), labels("naive", "complex"), false)["id"]);
    (void)m.create(requestOn(3), labels("actpermoma", "complex"), true);  // paused, no outcome
  };
  EpisodeManager memory(backend(2));
  fill(memory);
  const std::vector<nlohmann::json> expected{3, 2, 2, 2, 2, 1, 1};
  EXPECT_EQ(filterCounts(memory), expected);
  EpisodeManager stored(backend(2), withStore(std::make_shared<ServerStore>(dir / "s.sqlite")));
  fill(stored);
  EXPECT_EQ(filterCounts(stored), expected);
}

TEST(ServerStore, EpisodesForgottenFromMemoryAreReadBack) {
  apm::test::TempDir dir;
  EpisodeManagerConfig c = withStore(std::make_shared<ServerStore>(dir / "s.sqlite"));
  c.max_kept = 1;
  EpisodeManager m(backend(2), c);
  const std::string a = m.create(requestOn(1), {}, false)["id"];
  waitEnded(m, a);
  const std::string b = m.create(requestOn(2), {}, false)["id"];
  waitEnded(m, b);
  EXPECT_EQ(m.get(a)["status"], "finished");  // no longer in memory: from the database
  EXPECT_EQ(nlohmann::json::parse(m.steps(a)).size(), 2U);
  m.remove(a);
  EXPECT_EQ(status([&] { (void)m.get(a); }), 404);
  EXPECT_EQ(status([&] { m.remove(a); }), 404);
  m.remove(b);  // in memory: the Removed event deletes it from the database too
  EXPECT_EQ(m.list({}, 0, 10)["total"], 0);
}

TEST(ServerStore, AnEndedEpisodeIsReadBackFromTheDatabaseTheSameAsItWas) {
  apm::test::TempDir dir;
  auto store = std::make_shared<ServerStore>(dir / "s.sqlite");
  EpisodeManager with_store(backend(3), withStore(store));
  EpisodeManager in_memory(backend(3));
  const std::string a = with_store.create(requestOn(1), {{"policy", "naive"}}, false)["id"];
  const std::string b = in_memory.create(requestOn(1), {{"policy", "naive"}}, false)["id"];
  const nlohmann::json va = waitEnded(with_store, a);
  const nlohmann::json vb = waitEnded(in_memory, b);
  ASSERT_EQ(va["status"], "finished");
  // The same answers either way, whether kept in memory or read back.
  auto without_id = [](nlohmann::json v) {
    v.erase("id");
    return v;
  };
  EXPECT_EQ(without_id(with_store.get(a)), without_id(in_memory.get(b)));
  EXPECT_EQ(with_store.steps(a), in_memory.steps(b));
  // GET's text, the snapshot spliced in, is the same document.
  EXPECT_EQ(nlohmann::json::parse(with_store.getText(a)), with_store.get(a));
  EXPECT_EQ(nlohmann::json::parse(in_memory.getText(b)), in_memory.get(b));
  const std::string fresh = in_memory.create(requestOn(2), {}, true)["id"];  // no step yet
  EXPECT_TRUE(nlohmann::json::parse(in_memory.getText(fresh))["last_snapshot"].is_null());
  EXPECT_EQ(nlohmann::json::parse(in_memory.getText(fresh)), in_memory.get(fresh));
  EXPECT_EQ(nlohmann::json::parse(with_store.steps(a)).size(), 3U);
  const EpisodeLog la = with_store.log(a);
  const EpisodeLog lb = in_memory.log(b);
  EXPECT_EQ(la.request, lb.request);
  EXPECT_EQ(la.result, lb.result);
  ASSERT_EQ(la.snapshots.size(), 3U);
  EXPECT_EQ(*la.snapshots.back(), *lb.snapshots.back());
  EXPECT_EQ(status([&] { (void)with_store.stop(a); }), 409);
  EXPECT_EQ(status([&] { (void)with_store.step(a); }), 409);
}

TEST(ServerStore, PastTheCapTheOldestSceneNoStoredEpisodeNamesGoes) {
  apm::test::TempDir dir;
  auto store = std::make_shared<ServerStore>(dir / "s.sqlite");
  SceneRegistry scenes(std::make_shared<test::FakeSceneSource>(), 2, store);
  EpisodeManager m(backend(1), withStore(store));
  const std::string first = scenes.create("simple", 1).id;
  (void)m.create(requestOn(1), {{"scene_id", first}}, true);  // names scene-1
  (void)scenes.create("simple", 2);
  const std::string third = scenes.create("simple", 3).id;  // scene-2 goes
  EXPECT_TRUE(scenes.find(first));
  EXPECT_FALSE(scenes.find("scene-2"));
  EXPECT_TRUE(scenes.find(third));
  EXPECT_EQ(scenes.size(), 2U);
  (void)m.create(requestOn(2), {{"scene_id", third}}, true);
  EXPECT_EQ(status([&] { (void)scenes.create("simple", 4); }), 429);  // both named
}

TEST(ServerStore, EpisodesADeadProcessLeftRunningEndAsErrors) {
  apm::test::TempDir dir;
  const auto path = dir / "s.sqlite";
  auto first = std::make_shared<ServerStore>(path);
  // A manual episode that took two steps, its process still "alive" (never told the end).
  EpisodeManager m(backend(10), withStore(first));
  const std::string id = m.create(requestOn(5), {}, true)["id"];
  (void)m.step(id);
  (void)m.step(id);
  ServerStore second(path);  // what a restarted server opens, as after a kill -9
  EXPECT_EQ(second.endInterruptedEpisodes(), 1U);
  const auto view = second.episodeView(id, true);
  ASSERT_TRUE(view);
  EXPECT_EQ((*view)["status"], "error");
  EXPECT_NE((*view)["error"].get<std::string>().find("interrupted"), std::string::npos);
  EXPECT_EQ((*view)["steps"], 2);
  EXPECT_EQ((*view)["last_snapshot"], m.get(id)["last_snapshot"]);
}

TEST(ServerStore, ScenesSurviveAndIdsContinue) {
  apm::test::TempDir dir;
  const auto path = dir / "s.sqlite";
  auto source = std::make_shared<test::FakeSceneSource>();
  std::string id;
  {
    SceneRegistry r(source, 10000, std::make_shared<ServerStore>(path));
    id = r.create("complex", 9).id;
  }
  SceneRegistry again(source, 10000, std::make_shared<ServerStore>(path));
  const auto found = again.find(id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->kind, "complex");
  EXPECT_EQ(found->seed, 9U);
  EXPECT_EQ(found->scene, source->generate("complex", 9));
  EXPECT_EQ(again.create("simple", 1).id, "scene-2");
  EXPECT_FALSE(again.find("scene-99"));
}

TEST(ServerStore, SweepsAreKeptInOrder) {
  apm::test::TempDir dir;
  ServerStore s(dir / "s.sqlite");
  s.putSweep({"sweep-2", "running", {{"seeds", 3}}, {{"done", 1}}});
  s.putSweep({"sweep-1", "finished", {{"seeds", 1}}, {{"done", 1}}});
  s.putSweep({"sweep-2", "finished", {{"seeds", 3}}, {{"done", 3}}});
  const auto all = s.sweeps();
  ASSERT_EQ(all.size(), 2U);
  EXPECT_EQ(all[0].id, "sweep-1");
  EXPECT_EQ(all[1].status, "finished");
  EXPECT_EQ(all[1].progress["done"], 3);
  EXPECT_EQ(s.lastSweepNumber(), 2U);
  EXPECT_FALSE(s.sweep("sweep-3"));
}

TEST(ServerStore, ForeignFilesAreRefusedNamingThePathAndLeftUntouched) {
  apm::test::TempDir dir;
  const auto garbage = dir / "notes.txt";
  std::ofstream(garbage) << "not a database, someone's notes\n";
  try {
    ServerStore s(garbage);
    FAIL() << "opened a text file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(garbage.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(fileText(garbage), "not a database, someone's notes\n");

  const auto other = dir / "other.sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const std::string before = fileText(other);
  EXPECT_THROW(ServerStore s(other), std::runtime_error);
  EXPECT_EQ(fileText(other), before);

  const auto newer = dir / "newer.sqlite";
  { ServerStore s(newer); }
  ASSERT_EQ(sqlite3_open(newer.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  try {
    ServerStore s(newer);
    FAIL() << "opened schema version 99";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ServerStore s(dir.path()), std::runtime_error);  // a folder
}

TEST(ServerStore, IdNumbersParseOnlyTheirOwnForm) {
  EXPECT_EQ(idNumber("episode-12", "episode-"), 12U);
  EXPECT_EQ(idNumber("episode-", "episode-"), 0U);
  EXPECT_EQ(idNumber("episode-1x", "episode-"), 0U);
  EXPECT_EQ(idNumber("scene-3", "episode-"), 0U);
  EXPECT_EQ(idNumber("episode-99999999999999999999999", "episode-"), 0U);
}

}  // namespace
}  // namespace apm::server
