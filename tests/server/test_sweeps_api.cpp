// Sweeps over REST against a scripted backend: queued, run to the end with progress, stopped,
// resumed after a restart from the database, results in every format; every misuse an error.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>

#include "apm/server/api_error.hpp"
#include "apm/server/http_server.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"
#include "../experiments/temp_dir.hpp"

namespace apm::server {
namespace {

// Episodes "stored" in a set shared by every backend instance (the results database).
struct FakeSweepBackend final : SweepBackend {
  std::shared_ptr<std::set<int>> stored = std::make_shared<std::set<int>>();
  int episode_ms = 2;

  nlohmann::json plan(const nlohmann::json& spec) const override {
    for (const auto& [key, value] : spec.items())
      if (key != "episodes") throw ApiError(400, "bad_request", "unknown field '" + key + "'", key);
    if (!spec.contains("episodes") || !spec["episodes"].is_number_integer())
      throw ApiError(400, "bad_request", "episodes must be an integer", "episodes");
    const int n = spec["episodes"];
    if (n < 1 || n > 100000) throw ApiError(422, "out_of_range", "episodes must be in [1, 100000]", "episodes");
    return {{"episodes", n}, {"planned", n}, {"cells", {"naive"}}};
  }
  SweepCounts run(const nlohmann::json& spec, std::atomic<bool>& stop,
                  const std::function<void(const SweepCounts&)>& on_progress) const override {
    SweepCounts c;
    c.planned = spec["planned"];
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < static_cast<int>(c.planned); ++i) {
      if (stored->count(i)) {
        ++c.skipped;
        continue;
      }
      if (stop) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(episode_ms));
      stored->insert(i);
      ++c.done;
      c.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      on_progress(c);
    }
    return c;
  }
  std::string results(const nlohmann::json& spec, const std::string& format) const override {
    if (format == "json") return nlohmann::json{{"episodes", stored->size()}, {"planned", spec["planned"]}}.dump();
    return format + ":" + std::to_string(stored->size());
  }
};

// Generous deadlines: CI machines are shared, and a loaded one must not fail a correct sweep.
constexpr auto kSweepDeadline = std::chrono::seconds(60);

nlohmann::json waitFor(const SweepManager& m, const std::string& id, const std::string& status) {
  nlohmann::json v;
  const auto deadline = std::chrono::steady_clock::now() + kSweepDeadline;
  while (std::chrono::steady_clock::now() < deadline) {
    v = m.get(id);
    if (v["status"] == status) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return v;
}

struct SweepServer {
  explicit SweepServer(std::shared_ptr<SweepManager> sweeps) : http(config(), router(std::move(sweeps))) {
    http.start();
  }
  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    return c;
  }
  static std::shared_ptr<Router> router(std::shared_ptr<SweepManager> sweeps) {
    ApiContext c = test::testContext();
    c.sweeps = std::move(sweeps);
    return makeApiRouter(c);
  }
  test::ClientResponse call(const std::string& method, const std::string& target, const std::string& body = "") {
    return test::request(http.port(), method, target, body);
  }
  HttpServer http;
};

TEST(SweepsApi, ASweepRunsToItsEndWithProgressAndResults) {
  auto backend = std::make_shared<FakeSweepBackend>();
  auto sweeps = std::make_shared<SweepManager>(backend);
  SweepServer s(sweeps);
  const auto created = s.call("POST", "/api/sweeps", R"({"episodes": 20})");
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string id = nlohmann::json::parse(created.body)["id"];
  EXPECT_EQ(id, "sweep-1");
  const auto done = waitFor(*sweeps, id, "finished");
  ASSERT_EQ(done["status"], "finished") << done.dump();
  EXPECT_EQ(done["progress"]["done"], 20);
  EXPECT_EQ(done["progress"]["completed"], 20);
  EXPECT_DOUBLE_EQ(done["progress"]["fraction"].get<double>(), 1.0);
  EXPECT_GT(done["progress"]["rate_per_min"].get<double>(), 0.0);
  EXPECT_EQ(done["progress"]["eta_s"], 0.0);
  const auto got = nlohmann::json::parse(s.call("GET", "/api/sweeps/" + id).body);
  EXPECT_EQ(got["spec"]["planned"], 20);
  EXPECT_EQ(nlohmann::json::parse(s.call("GET", "/api/sweeps").body)["sweeps"].size(), 1U);
  const auto json = s.call("GET", "/api/sweeps/" + id + "/results");
  EXPECT_EQ(json.status, 200);
  EXPECT_EQ(json.content_type, "application/json");
  EXPECT_EQ(nlohmann::json::parse(json.body)["episodes"], 20);
  const auto csv = s.call("GET", "/api/sweeps/" + id + "/results?format=csv");
  EXPECT_EQ(csv.body, "csv:20");
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  EXPECT_EQ(s.call("GET", "/api/sweeps/" + id + "/results?format=md").content_type, "text/markdown; charset=utf-8");
  EXPECT_EQ(s.call("GET", "/api/sweeps/" + id + "/results?format=episodes.csv").body, "episodes.csv:20");
  EXPECT_EQ(s.call("GET", "/api/sweeps/" + id + "/results?format=xml").status, 422);
  EXPECT_EQ(s.call("POST", "/api/sweeps/" + id + "/stop").status, 409);
}

TEST(SweepsApi, StopEndsARunningSweepAndApiStopEndsEverySweep) {
  auto backend = std::make_shared<FakeSweepBackend>();
  backend->episode_ms = 20;
  auto sweeps = std::make_shared<SweepManager>(backend);
  SweepServer s(sweeps);
  const std::string a = nlohmann::json::parse(s.call("POST", "/api/sweeps", R"({"episodes": 1000})").body)["id"];
  const std::string b = nlohmann::json::parse(s.call("POST", "/api/sweeps", R"({"episodes": 1000})").body)["id"];
  waitFor(*sweeps, a, "running");
  EXPECT_EQ(nlohmann::json::parse(s.call("POST", "/api/sweeps/" + a + "/stop").body)["id"], a);
  EXPECT_EQ(waitFor(*sweeps, a, "stopped")["status"], "stopped");
  EXPECT_LT(backend->stored->size(), 1000U);
  waitFor(*sweeps, b, "running");
  const auto all = s.call("POST", "/api/stop");
  EXPECT_EQ(all.status, 200) << all.body;
  EXPECT_EQ(waitFor(*sweeps, b, "stopped")["status"], "stopped");
}

TEST(SweepsApi, BadRequestsAreErrorsAndNoManagerIs501) {
  SweepServer s(std::make_shared<SweepManager>(std::make_shared<FakeSweepBackend>()));
  EXPECT_EQ(s.call("POST", "/api/sweeps", "{not json").status, 400);
  EXPECT_EQ(s.call("POST", "/api/sweeps", "[1]").status, 400);
  const auto unknown = s.call("POST", "/api/sweeps", R"({"episodes": 2, "colour": 1})");
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(nlohmann::json::parse(unknown.body)["error"]["field"], "colour");
  const auto range = s.call("POST", "/api/sweeps", R"({"episodes": 0})");
  EXPECT_EQ(range.status, 422);
  EXPECT_EQ(nlohmann::json::parse(range.body)["error"]["field"], "episodes");
  EXPECT_EQ(s.call("GET", "/api/sweeps/sweep-9").status, 404);
  EXPECT_EQ(s.call("GET", "/api/sweeps/sweep-9/results").status, 404);

  SweepServer none(nullptr);
  EXPECT_EQ(none.call("POST", "/api/sweeps", R"({"episodes": 2})").status, 501);
  EXPECT_EQ(none.call("GET", "/api/sweeps").status, 501);
}

TEST(SweepsApi, TooManyQueuedSweepsIs429) {
  auto backend = std::make_shared<FakeSweepBackend>();
  backend->episode_ms = 50;
  SweepManagerConfig c;
  c.max_queued = 2;
  SweepManager m(backend, c);
  (void)m.create({{"episodes", 100}});
  (void)m.create({{"episodes", 100}});
  try {
    (void)m.create({{"episodes", 1}});
    FAIL() << "a third sweep was queued";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 429);
  }
  EXPECT_EQ(m.stopAll(), 2U);
}

TEST(SweepsApi, ASweepCutShortByTheServersEndResumesAtTheNextStart) {
  apm::test::TempDir dir;
  auto backend = std::make_shared<FakeSweepBackend>();
  backend->episode_ms = 5;
  const auto path = dir / "server.sqlite";
  std::string id;
  {
    SweepManagerConfig c;
    c.store = std::make_shared<ServerStore>(path);
    SweepManager m(backend, c);
    id = m.create({{"episodes", 200}})["id"];
    const auto deadline = std::chrono::steady_clock::now() + kSweepDeadline;
    while (backend->stored->size() < 20 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }  // the server goes away mid-sweep
  const std::size_t before = backend->stored->size();
  ASSERT_GE(before, 20U);
  ASSERT_LT(before, 200U);
  SweepManagerConfig c;
  c.store = std::make_shared<ServerStore>(path);
  SweepManager again(backend, c);
  const auto done = waitFor(again, id, "finished");
  ASSERT_EQ(done["status"], "finished") << done.dump();
  EXPECT_EQ(done["progress"]["skipped"], before);
  EXPECT_EQ(done["progress"]["done"], 200 - before);
  EXPECT_EQ(backend->stored->size(), 200U);
  // Long enough (50 s of episodes) that the stop below always finds it running.
  EXPECT_EQ(again.create({{"episodes", 10000}})["id"], "sweep-2");
  // A stopped sweep stays stopped over a restart.
  (void)again.stop("sweep-2");
  SweepManager third(backend, c);
  EXPECT_EQ(third.get("sweep-2")["status"], "stopped");
  EXPECT_EQ(third.get(id)["status"], "finished");
}

// The server ends right after a user's stop, before or while the runner winds the sweep down:
// the next start must not resume it, whichever of the two the runner saw first.
TEST(SweepsApi, AStopFollowedAtOnceByTheServersEndIsNotResumed) {
  apm::test::TempDir dir;
  auto backend = std::make_shared<FakeSweepBackend>();
  backend->episode_ms = 5;
  const auto path = dir / "server.sqlite";
  for (int round = 0; round < 5; ++round) {
    std::string id;
    {
      SweepManagerConfig c;
      c.store = std::make_shared<ServerStore>(path);
      SweepManager m(backend, c);
      id = m.create({{"episodes", 10000}})["id"];
      if (round % 2 == 1) (void)waitFor(m, id, "running");  // odd rounds: stopped while running
      (void)m.stop(id);
    }
    const std::size_t stored_at_end = backend->stored->size();
    SweepManagerConfig c;
    c.store = std::make_shared<ServerStore>(path);
    SweepManager again(backend, c);
    EXPECT_EQ(again.get(id)["status"], "stopped") << "round " << round;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(backend->stored->size(), stored_at_end) << "round " << round << ": the stopped sweep ran on";
  }
}

TEST(SweepsApi, ProgressIsPublishedOnTheSweepsTopic) {
  auto backend = std::make_shared<FakeSweepBackend>();
  std::mutex mutex;
  std::vector<nlohmann::json> messages;
  SweepManagerConfig c;
  c.publish = [&](const std::string& topic, std::shared_ptr<const std::string> text, bool droppable) {
    std::lock_guard lock(mutex);
    const auto status = nlohmann::json::parse(*text)["view"]["status"];
    EXPECT_EQ(droppable, status == "queued" || status == "running");
    EXPECT_EQ(topic, "sweep:sweep-1");
    messages.push_back(nlohmann::json::parse(*text));
  };
  SweepManager m(backend, c);
  (void)m.create({{"episodes", 5}});
  waitFor(m, "sweep-1", "finished");
  std::lock_guard lock(mutex);
  ASSERT_GE(messages.size(), 7U);  // queued, running, 5 episodes, finished
  EXPECT_EQ(messages.front()["view"]["status"], "queued");
  EXPECT_EQ(messages.back()["view"]["status"], "finished");
  EXPECT_EQ(messages.back()["type"], "sweep");
}

TEST(SweepProgress, RateAndEtaComeFromThisRunsEpisodes) {
  const auto p = progressJson({100, 40, 20, 0, 60.0});  // 20 in a minute, 40 left
  EXPECT_EQ(p["completed"], 60);
  EXPECT_DOUBLE_EQ(p["rate_per_min"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(p["eta_s"].get<double>(), 120.0);
  EXPECT_TRUE(progressJson({10, 0, 0, 0, 0.0})["eta_s"].is_null());
}

}  // namespace
}  // namespace apm::server
