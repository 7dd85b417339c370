// The planning server over loopback, with a scripted episode backend whose snapshots are the
// size of a real step's (about 53 KB of JSON: a 30-step episode's log is about 1.6 MB):
//  - REST latency of GET /api/episodes/{id} under an open-loop load (requests leave on a fixed
//    schedule whatever the server does, so a slow answer delays no later request's clock and
//    queueing shows up in the latency); several keep-alive connections.
//  - WebSocket step delivery to 10 subscribers: from the Stepped event (stamped by a listener
//    that runs just before the hub, same steady clock, same process) to the subscriber's
//    receipt of that step's message.
// Targets: p99 under 5 ms at 1,000 requests/s; every step to 10 subscribers within 50 ms.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"
#include "apm/server/http_server.hpp"
#include "apm/server/ws_hub.hpp"
#include "ws_client.hpp"

namespace {

using namespace apm::server;
using Clock = std::chrono::steady_clock;
namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

constexpr std::size_t kSnapshotBytes = 53 * 1024;

// A snapshot-shaped JSON of about `bytes`: paths of 2D points, as a planning step's are.
nlohmann::json realisticSnapshot(std::size_t bytes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  nlohmann::json paths = nlohmann::json::array();
  nlohmann::json snap{{"step", 0}, {"paths", paths}};
  while (snap.dump().size() < bytes) {
    nlohmann::json path = nlohmann::json::array();
    for (int i = 0; i < 60; ++i) path.push_back({coord(rng), coord(rng)});
    snap["paths"].push_back(std::move(path));
  }
  return snap;
}

struct BenchHandle final : EpisodeHandle {
  BenchHandle(const nlohmann::json& snapshot, int steps, int ms)
      : snap(snapshot), steps_to_end(steps), step_ms(ms) {}
  bool step() override {
    if (finished()) return false;
    if (step_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
    ++taken;
    return true;
  }
  void stop() override { halted = true; }
  bool finished() const override { return halted || taken >= steps_to_end; }
  bool stoppedByUser() const override { return halted.load(); }
  nlohmann::json result() const override {
    return {{"steps", taken.load()}, {"outcome", "success"}};
  }
  nlohmann::json lastSnapshot() const override {
    nlohmann::json s = snap;
    s["step"] = taken - 1;
    return s;
  }
  const nlohmann::json& snap;
  int steps_to_end;
  int step_ms;
  std::atomic<int> taken{0};
  std::atomic<bool> halted{false};
};

struct BenchBackend final : EpisodeBackend {
  nlohmann::json snapshot = realisticSnapshot(kSnapshotBytes, 7);
  int steps = 5;
  int step_ms = 0;
  std::vector<std::string> policies() const override { return {"actpermoma"}; }
  std::unique_ptr<EpisodeHandle> open(const EpisodeRequest&) const override {
    return std::make_unique<BenchHandle>(snapshot, steps, step_ms);
  }
};

struct BenchScenes final : SceneSource {
  std::vector<std::string> kinds() const override { return {"simple"}; }
  nlohmann::json generate(const std::string& kind, std::uint64_t seed) const override {
    return {{"kind", kind}, {"seed", seed}};
  }
};

// Stamps each Stepped event of one episode with the steady clock (runs before the hub).
struct StepStamps final : EpisodeListener {
  explicit StepStamps(std::size_t steps) : at_ns(steps) {}
  void onEpisodeEvent(const EpisodeEvent& e) noexcept override {
    if (e.kind == EpisodeEvent::Kind::Stepped && e.step_index < at_ns.size())
      at_ns[e.step_index] = Clock::now().time_since_epoch().count();
  }
  std::vector<std::atomic<std::int64_t>> at_ns;
};

struct Server {
  Server(std::shared_ptr<BenchBackend> backend,
         std::vector<std::shared_ptr<EpisodeListener>> listeners, std::shared_ptr<WsHub> hub)
      : http(config(), router(std::move(backend), std::move(listeners)), std::move(hub)) {
    http.start();
  }
  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    c.threads = 2;
    return c;
  }
  std::shared_ptr<Router> router(std::shared_ptr<BenchBackend> backend,
                                 std::vector<std::shared_ptr<EpisodeListener>> listeners) {
    EpisodeManagerConfig episodes;
    episodes.listeners = std::move(listeners);
    ApiContext c;
    c.info = {"bench", "bench"};
    c.scenes = std::make_shared<SceneRegistry>(std::make_shared<BenchScenes>());
    c.episodes = std::make_shared<EpisodeManager>(std::move(backend), episodes);
    manager = c.episodes;
    return makeApiRouter(c);
  }
  // Creates an automatic episode and waits for it to finish; returns its id.
  std::string runEpisode() {
    EpisodeRequest request;
    request.scene = {{"kind", "simple"}, {"seed", 1}};
    const std::string id =
        manager->create(request, nlohmann::json::object(), false).at("id").get<std::string>();
    while (manager->get(id).at("status") != "finished")
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return id;
  }
  std::shared_ptr<EpisodeManager> manager;
  HttpServer http;
};

double quantileMs(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// One keep-alive connection sending `count` GETs, request k due at start + offset + k * period;
// each latency runs from the due time (not the send time) to the full response.
void pacedClient(std::uint16_t port, const std::string& target, Clock::time_point first,
                 Clock::duration period, int count, std::vector<double>& latencies_ms,
                 std::atomic<int>& errors) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect({net::ip::make_address("127.0.0.1"), port});
  stream.socket().set_option(net::ip::tcp::no_delay(true));
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));  // the server checks it
  req.keep_alive(true);
  beast::flat_buffer buffer;
  for (int k = 0; k < count; ++k) {
    const auto due = first + k * period;
    std::this_thread::sleep_until(due);
    beast::error_code ec;
    http::write(stream, req, ec);
    http::response<http::string_body> res;
    if (!ec) http::read(stream, buffer, res, ec);
    if (ec || res.result_int() != 200) {
      ++errors;
      if (ec) return;
      continue;
    }
    latencies_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - due).count());
  }
}

// REST: GET /api/episodes/{id} (a finished episode, its last ~53 KB snapshot in the answer).
void BM_RestGetEpisode(benchmark::State& state) {
  const int rate_per_s = static_cast<int>(state.range(0));
  const int connections = static_cast<int>(state.range(1));
  const int total = 3 * rate_per_s;  // three seconds
  Server server(std::make_shared<BenchBackend>(), {}, nullptr);
  const std::string target = "/api/episodes/" + server.runEpisode();
  std::vector<double> all;
  std::size_t response_bytes = 0;
  int errors_seen = 0;
  for (auto _ : state) {
    std::vector<std::vector<double>> latencies(static_cast<std::size_t>(connections));
    std::atomic<int> errors{0};
    const auto period = std::chrono::nanoseconds(1'000'000'000LL * connections / rate_per_s);
    const auto first = Clock::now() + std::chrono::milliseconds(50);
    std::vector<std::thread> clients;
    for (int c = 0; c < connections; ++c)
      clients.emplace_back([&, c] {
        pacedClient(server.http.port(), target, first + c * period / connections, period,
                    total / connections, latencies[static_cast<std::size_t>(c)], errors);
      });
    for (auto& t : clients) t.join();
    for (const auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
    errors_seen += errors.load();
  }
  // What one answer costs in process (the episode's view copied and serialised), no network.
  const std::string id = target.substr(target.rfind('/') + 1);
  const auto t0 = Clock::now();
  constexpr int kInProcess = 200;
  for (int i = 0; i < kInProcess; ++i) response_bytes = server.manager->getText(id).size();
  state.counters["view_dump_ms"] =
      std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / kInProcess;
  state.counters["requests"] = static_cast<double>(all.size());
  state.counters["errors"] = errors_seen;
  state.counters["response_KB"] = static_cast<double>(response_bytes) / 1024.0;
  state.counters["p50_ms"] = quantileMs(all, 0.50);
  state.counters["p99_ms"] = quantileMs(all, 0.99);
  state.counters["max_ms"] = quantileMs(all, 1.0);
}
BENCHMARK(BM_RestGetEpisode)
    ->ArgNames({"req_per_s", "connections"})
    ->Args({1000, 4})
    ->Args({1000, 8})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Reads one subscriber's messages until the episode's end, stamping each step's arrival.
void subscriberLoop(apm::server::test::WsClient& client, std::vector<std::int64_t>& received_ns,
                    std::atomic<int>& dropped) {
  for (;;) {
    const auto m = client.read(std::chrono::seconds(30));
    const auto now = Clock::now().time_since_epoch().count();
    if (!m.ok) return;
    // {"type":"step","episode":"...","index":K,... : the index without parsing 53 KB.
    if (m.data.rfind(R"({"type":"step")", 0) == 0) {
      const auto at = m.data.find(R"("index":)");
      const auto k = static_cast<std::size_t>(std::stoul(m.data.substr(at + 8, 12)));
      if (k < received_ns.size()) received_ns[k] = now;
    } else if (m.data.rfind(R"({"type":"dropped")", 0) == 0) {
      dropped += nlohmann::json::parse(m.data).at("count").get<int>();
    } else if (m.data.find(R"("event":"ended")") != std::string::npos) {
      return;
    }
  }
}

// WebSocket: every step of one episode to 10 subscribers, one step every step_ms.
void BM_WsStepsToSubscribers(benchmark::State& state) {
  const int subscribers = static_cast<int>(state.range(0));
  const int step_ms = static_cast<int>(state.range(1));
  constexpr int kSteps = 100;
  auto backend = std::make_shared<BenchBackend>();
  backend->steps = kSteps;
  backend->step_ms = step_ms;
  auto hub = std::make_shared<WsHub>();
  auto stamps = std::make_shared<StepStamps>(kSteps);
  Server server(backend, {stamps, hub}, hub);
  std::vector<double> latencies_ms;
  std::size_t delivered = 0;
  std::atomic<int> dropped{0};
  for (auto _ : state) {
    std::vector<std::unique_ptr<apm::server::test::WsClient>> clients;
    for (int i = 0; i < subscribers; ++i) {
      clients.push_back(std::make_unique<apm::server::test::WsClient>(server.http.port()));
      clients.back()->send({{"op", "subscribe"}, {"topic", "episodes"}});
      (void)clients.back()->readJson();
    }
    std::vector<std::vector<std::int64_t>> received(static_cast<std::size_t>(subscribers),
                                                    std::vector<std::int64_t>(kSteps, 0));
    std::vector<std::thread> readers;
    for (int i = 0; i < subscribers; ++i)
      readers.emplace_back([&, i] {
        subscriberLoop(*clients[static_cast<std::size_t>(i)], received[static_cast<std::size_t>(i)],
                       dropped);
      });
    server.runEpisode();
    for (auto& t : readers) t.join();
    for (const auto& r : received)
      for (std::size_t k = 0; k < r.size(); ++k) {
        if (r[k] == 0) continue;
        ++delivered;
        latencies_ms.push_back(static_cast<double>(r[k] - stamps->at_ns[k].load()) / 1e6);
      }
  }
  state.counters["deliveries"] = static_cast<double>(delivered);
  state.counters["expected"] = subscribers * kSteps;
  state.counters["dropped"] = dropped.load();
  state.counters["message_KB"] = static_cast<double>(kSnapshotBytes) / 1024.0;
  state.counters["p50_ms"] = quantileMs(latencies_ms, 0.50);
  state.counters["p99_ms"] = quantileMs(latencies_ms, 0.99);
  state.counters["max_ms"] = quantileMs(latencies_ms, 1.0);
}
BENCHMARK(BM_WsStepsToSubscribers)
    ->ArgNames({"subscribers", "step_ms"})
    ->Args({10, 20})  // paced like a (fast) planner
    ->Args({10, 0})   // a burst: steps as fast as the manager makes them
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
