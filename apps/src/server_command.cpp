#include "apm/app/server_command.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <atomic>
#include <cstdio>
#include <future>
#include <optional>
#include <thread>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "apm/app/command_line.hpp"
#include "apm/app/data_paths.hpp"
#include "apm/app/robot_data.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/app/sim_scene_preview.hpp"
#include "apm/app/sim_scene_source.hpp"
#include "apm/app/sim_step_renderer.hpp"
#include "apm/app/sim_sweep_backend.hpp"
#include "apm/experiments/build_commit.hpp"
#include "apm/server/api.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/http_server.hpp"
#include "apm/server/render_streamer.hpp"
#include "apm/server/ws_hub.hpp"

namespace apm::app {
namespace {

using RunnerPtr = std::shared_ptr<const experiments::EpisodeRunner>;

// The runner (robot model + reachability map, ~1 s to load, minutes to build) is made on a
// thread of its own from the start, so no request's I/O thread waits for it: until it is ready,
// an episode is refused with 503 saying why; a sweep (on its own thread) waits for it. The thread
// is detached: a server stopped during a first map build exits without waiting minutes for it.
class BackgroundRunner {
 public:
  BackgroundRunner(const DataPaths& paths, std::ostream& log) {
    auto promise = std::make_shared<std::promise<RunnerPtr>>();
    future_ = promise->get_future().share();
    std::thread([promise, paths, &log] {
      try {
        promise->set_value(makeEpisodeRunner(paths, log, "--reachability FILE"));
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    }).detach();
  }
  [[nodiscard]] bool ready() const {
    return future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }
  // Waiting sweeps give up (the server is stopping; they resume at the next start).
  void abandon() { *abandoned_ = true; }

  // For request threads: 503 unless ready within 2 s.
  [[nodiscard]] std::function<RunnerPtr()> forRequests() const {
    return [future = future_]() -> RunnerPtr {
      if (future.wait_for(std::chrono::seconds(2)) != std::future_status::ready)
        throw server::ApiError(503, "unavailable",
                               "the robot's reachability map is still loading (see the server's "
                               "log); retry in a moment");
      return get(future);
    };
  }
  // For the sweep thread: waits until ready or abandoned.
  [[nodiscard]] std::function<RunnerPtr()> waiting() const {
    return [future = future_, abandoned = abandoned_]() -> RunnerPtr {
      while (future.wait_for(std::chrono::milliseconds(500)) != std::future_status::ready)
        if (*abandoned) throw std::runtime_error("the server is stopping");
      return get(future);
    };
  }

 private:
  static RunnerPtr get(const std::shared_future<RunnerPtr>& future) {
    try {
      return future.get();
    } catch (const std::exception& e) {
      throw server::ApiError(503, "unavailable", std::string("the simulator cannot run: ") + e.what());
    }
  }
  std::shared_future<RunnerPtr> future_;
  std::shared_ptr<std::atomic<bool>> abandoned_ = std::make_shared<std::atomic<bool>>(false);
};

// Where data comes from; a bad APM_DATA_DIR is said here rather than thrown from the usage text.
std::string dataPathsHelp() {
  try {
    return describeDataPaths(resolveDataPaths());
  } catch (const std::invalid_argument& e) {
    return std::string("data paths: ") + e.what() + "\n";
  }
}

}  // namespace

std::filesystem::path ServerCommand::resultsDb() const {
  std::filesystem::path p = db;
  p.replace_filename(db.stem().string() + "-results" + db.extension().string());
  return p;
}

std::string serverUsage() {
  const server::ServerConfig d;
  const ServerCommand dc;
  const auto n = [](auto v) { return std::to_string(v); };
  return "usage: actpermoma-server [--host ADDR] [--port N] [--threads N] [--db FILE] [--web DIR]\n"
         "                         [--token T] [--reachability FILE] [--models DIR]\n"
         "                         [--sweep-threads N] [--allowed-hosts LIST] [--allowed-origins LIST]\n"
         "                         [--insecure] [limits below]\n"
         "  --host ADDR          address to listen on (default 127.0.0.1: this machine only); beyond\n"
         "                       loopback it needs --token, or --insecure\n"
         "  --port N             TCP port, 0 = any free port (default 8080)\n"
         "  --threads N          I/O threads, and workers running episodes, 1..64 (default 2)\n"
         "  --db FILE            the server's database: scenes, episodes with their steps, sweeps\n"
         "                       (default " + std::string(kDefaultServerDb) + " under the working folder;\n"
         "                       sweep results go beside it in FILE-results.sqlite)\n"
         "  --web DIR            folder of the browser UI's files (default: found as below, else a\n"
         "                       built-in index page)\n"
         "  --token T            require 'Authorization: Bearer T' (or ?access_token=T on GET and\n"
         "                       /ws) on every route but /api/health and the UI's files\n"
         "                       (default: $APM_TOKEN if set, else none)\n"
         "  --reachability FILE  the TIAGo++ reachability map (default: found as below)\n"
         "  --models DIR         the learnt grasp detector's weights folder, holding\n"
         "                       vgn/actpermoma_vgn.vgnw (default: found as below)\n"
         "  --sweep-threads N    threads a sweep runs episodes on, 1..256 (default: every core)\n"
         "  --allowed-hosts LIST Host names answered besides 127.0.0.1, localhost, [::1] and --host,\n"
         "                       comma-separated: NAME (any port) or NAME:PORT (others get 421)\n"
         "  --allowed-origins LIST  Origins trusted to change state and open WebSockets besides the\n"
         "                       server's own, comma-separated: https://ui.example:8443 (others 403)\n"
         "  --insecure           listen beyond loopback without a token (anyone who reaches the\n"
         "                       port can drive the robot)\n"
         "limits:\n"
         "  --max-connections N  HTTP connections at once, past it 503 (default " + n(d.max_http_connections) + ")\n"
         "  --max-websockets N   WebSockets at once, past it 503 (default " + n(d.max_websockets) + ")\n"
         "  --max-websockets-per-origin N  of them from one Origin (default " + n(d.max_websockets_per_origin) + ")\n"
         "  --header-timeout S   a request's headers within S seconds, else dropped (default " + n(d.header_timeout_s) + ")\n"
         "  --read-timeout S     the whole request within S seconds (default " + n(d.read_timeout_s) + ")\n"
         "  --ws-stall-timeout S a WebSocket taking nothing for S seconds while its queue overflows\n"
         "                       is closed (default " + n(dc.ws_stall_timeout_s) + ")\n"
         "  --manual-idle-timeout S  a paused manual episode not stepped for S seconds is stopped\n"
         "                       (default " + n(dc.manual_idle_timeout_s) + ")\n"
         "  --max-scenes N       scenes kept; past it the oldest no episode names goes (default " + n(dc.max_scenes) + ")\n"
         "Serves until SIGINT or SIGTERM.\n\n" +
         dataPathsHelp();
}

namespace {

// "a,b, c" -> {"a", "b", "c"}; empty entries are an error naming the flag.
std::vector<std::string> listFlag(const CommandLine& cl, const std::string& name) {
  std::vector<std::string> out;
  const auto v = stringFlag(cl, name);
  if (!v) return out;
  std::string item;
  std::istringstream in(*v);
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) throw std::invalid_argument("--" + name + ": an empty entry in '" + *v + "'");
    out.push_back(item);
  }
  return out;
}

void parseLimits(const CommandLine& cl, ServerCommand& c) {
  if (const auto v = intFlag(cl, "max-connections", 1, 10000)) c.config.max_http_connections = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "max-websockets", 1, 10000)) c.config.max_websockets = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "max-websockets-per-origin", 1, 10000))
    c.config.max_websockets_per_origin = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "header-timeout", 1, 3600)) c.config.header_timeout_s = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "read-timeout", 1, 3600)) c.config.read_timeout_s = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "ws-stall-timeout", 1, 3600)) c.ws_stall_timeout_s = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "manual-idle-timeout", 1, 7 * 24 * 3600))
    c.manual_idle_timeout_s = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "max-scenes", 1, 10'000'000)) c.max_scenes = static_cast<std::size_t>(*v);
}

}  // namespace

ServerCommand parseServerCommand(const std::vector<std::string>& args, const char* env_token) {
  const CommandLine cl = parseCommandLine(
      args,
      {"host", "port", "threads", "web", "token", "db", "reachability", "models", "sweep-threads",
       "allowed-hosts", "allowed-origins", "max-connections", "max-websockets",
       "max-websockets-per-origin", "header-timeout", "read-timeout", "ws-stall-timeout",
       "manual-idle-timeout", "max-scenes"},
      {"help", "insecure"});
  if (!cl.command.empty())
    throw std::invalid_argument("unexpected argument '" + cl.command + "' (see --help)");
  ServerCommand c;
  c.help = hasSwitch(cl, "help");
  if (const auto v = stringFlag(cl, "host")) c.config.host = *v;
  if (const auto v = intFlag(cl, "port", 0, 65535)) c.config.port = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "threads", 1, 64)) c.config.threads = static_cast<int>(*v);
  if (const auto v = stringFlag(cl, "web")) {
    c.config.web_dir = *v;
    c.web_given = true;
  }
  if (const auto v = stringFlag(cl, "db")) {
    if (v->empty()) throw std::invalid_argument("--db: empty path");
    c.db = *v;
  }
  if (const auto v = stringFlag(cl, "reachability")) c.reachability = *v;
  if (const auto v = stringFlag(cl, "models")) c.models = *v;
  if (const auto v = intFlag(cl, "sweep-threads", 1, 256)) c.sweep_threads = static_cast<unsigned>(*v);
  if (const auto v = stringFlag(cl, "token"))
    c.config.token = *v;
  else if (env_token)
    c.config.token = env_token;
  c.config.allowed_hosts = listFlag(cl, "allowed-hosts");
  c.config.allowed_origins = listFlag(cl, "allowed-origins");
  c.config.insecure = hasSwitch(cl, "insecure");
  parseLimits(cl, c);
  if (const auto err = c.config.validate(); !err.empty()) throw std::invalid_argument(err);
  return c;
}

int runServerCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  ServerCommand command;
  DataPaths paths;
  try {
    command = parseServerCommand(args, std::getenv("APM_TOKEN"));
    if (!command.help)
      paths = resolveDataPaths({command.reachability, command.config.web_dir, command.models});
  } catch (const std::invalid_argument& e) {
    err << "actpermoma-server: " << e.what() << "\n" << serverUsage();
    return 2;
  }
  if (command.help) {
    out << serverUsage();
    return 0;
  }
  if (!command.web_given && paths.web_dir.found()) command.config.web_dir = paths.web_dir.path.string();
  // Signals are waited for here, not handled asynchronously: block them before any thread
  // starts (threads inherit the mask), then sigwait.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  server::ApiContext api;
  api.info = {"0.1.0", experiments::buildCommit()};
  std::optional<BackgroundRunner> runner;
  std::shared_ptr<server::RenderStreamer> streamer;
  std::unique_ptr<server::HttpServer> http;
  try {
    api.store = std::make_shared<server::ServerStore>(command.db);
    api.scenes = std::make_shared<server::SceneRegistry>(std::make_shared<SimSceneSource>(),
                                                         command.max_scenes, api.store);
    err << dataPathsLine(paths) << std::endl;
    runner.emplace(paths, err);
    // Every step reaches WebSocket subscribers after the database has it.
    server::WsHubConfig hub_config;
    hub_config.stall_timeout_ms = command.ws_stall_timeout_s * 1000;
    auto hub = std::make_shared<server::WsHub>(hub_config);
    server::EpisodeManagerConfig episodes;
    episodes.workers = command.config.threads;
    episodes.manual_idle_timeout_ms = command.manual_idle_timeout_s * 1000;
    episodes.store = api.store;
    episodes.listeners.push_back(hub);
    // Render frames for WebSocket watchers, drawn on the streamer's thread.
    api.renderer = std::make_shared<SimStepRenderer>();
    streamer = std::make_shared<server::RenderStreamer>(hub, api.renderer);
    // The scene preview needs only the robot model (the URDF, read at its first request), not
    // the reachability map the runner is still loading.
    api.preview = std::make_shared<SimScenePreview>([paths] { return loadRobotModel(paths); });
    episodes.listeners.push_back(streamer);
    api.episodes = std::make_shared<server::EpisodeManager>(std::make_shared<SimEpisodeBackend>(runner->forRequests()), episodes);
    streamer->setEpisodes(api.episodes);
    server::SweepManagerConfig sweep_config;
    sweep_config.store = api.store;
    sweep_config.publish = [hub](const std::string& topic, std::shared_ptr<const std::string> text,
                                 bool droppable) { hub->publish(topic, std::move(text), droppable); };
    api.sweeps = std::make_shared<server::SweepManager>(
        std::make_shared<SimSweepBackend>(command.resultsDb(), runner->waiting(),
                                          command.sweep_threads > 0 ? command.sweep_threads
                                                                    : experiments::defaultSweepThreads()),
        sweep_config);
    http = std::make_unique<server::HttpServer>(command.config, server::makeApiRouter(api), hub);
    http->start();
  } catch (const std::runtime_error& e) {
    err << "actpermoma-server: " << e.what() << "\n";
    return 1;
  }
  out << "actpermoma-server: listening; open http://" << command.config.host << ":" << http->port()
      << (command.config.token.empty() ? "" : "  (every route but /api/health needs the token)")
      << std::endl;
  if (command.config.token.empty() && !server::isLoopbackAddress(command.config.host))
    err << "actpermoma-server: warning: listening beyond loopback without a token (--insecure): "
           "anyone who can reach the port can drive the robot"
        << std::endl;
  out << "actpermoma-server: database " << command.db.string() << ", sweep results "
      << command.resultsDb().string() << std::endl;
  int received = 0;
  sigwait(&signals, &received);
  out << "actpermoma-server: " << (received == SIGINT ? "SIGINT" : "SIGTERM")
      << ", shutting down" << std::endl;
  http->stop();
  streamer->stop();  // before the episode manager it reads from goes away
  runner->abandon();
  http.reset();          // its routes hold the managers
  api.sweeps.reset();    // a running sweep stops after its running episodes (stored)
  api.episodes.reset();  // running episodes stop
  if (!runner->ready()) {
    // The map build thread still runs; exiting normally would tear down what it uses.
    out << "actpermoma-server: stopped while the reachability map was being built (not saved)"
        << std::endl;
    std::fflush(nullptr);
    std::_Exit(0);
  }
  return 0;
}

}  // namespace apm::app
