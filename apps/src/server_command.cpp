#include "apm/app/server_command.hpp"

#include <csignal>
#include <cstdlib>
#include <ostream>
#include <stdexcept>

#include "apm/app/command_line.hpp"
#include "apm/app/episode_command.hpp"
#include "apm/app/sim_episode_backend.hpp"
#include "apm/app/sim_scene_source.hpp"
#include "apm/experiments/build_commit.hpp"
#include "apm/server/api.hpp"
#include "apm/server/http_server.hpp"

namespace apm::app {

std::string serverUsage() {
  return "usage: actpermoma-server [--host ADDR] [--port N] [--threads N] [--web DIR] [--token T]\n"
         "  --host ADDR   address to listen on (default 127.0.0.1: this machine only)\n"
         "  --port N      TCP port, 0 = any free port (default 8080)\n"
         "  --threads N   I/O threads, and workers running episodes, 1..64 (default 2)\n"
         "  --web DIR     folder of the browser UI's files (default: a built-in index page)\n"
         "  --token T     require 'Authorization: Bearer T' on mutating endpoints\n"
         "                (default: $APM_TOKEN if set, else none)\n"
         "Serves until SIGINT or SIGTERM.\n";
}

ServerCommand parseServerCommand(const std::vector<std::string>& args, const char* env_token) {
  const CommandLine cl = parseCommandLine(args, {"host", "port", "threads", "web", "token"}, {"help"});
  if (!cl.command.empty())
    throw std::invalid_argument("unexpected argument '" + cl.command + "' (see --help)");
  ServerCommand c;
  c.help = hasSwitch(cl, "help");
  if (const auto v = stringFlag(cl, "host")) c.config.host = *v;
  if (const auto v = intFlag(cl, "port", 0, 65535)) c.config.port = static_cast<int>(*v);
  if (const auto v = intFlag(cl, "threads", 1, 64)) c.config.threads = static_cast<int>(*v);
  if (const auto v = stringFlag(cl, "web")) c.config.web_dir = *v;
  if (const auto v = stringFlag(cl, "token"))
    c.config.token = *v;
  else if (env_token)
    c.config.token = env_token;
  if (const auto err = c.config.validate(); !err.empty()) throw std::invalid_argument(err);
  return c;
}

int runServerCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  ServerCommand command;
  try {
    command = parseServerCommand(args, std::getenv("APM_TOKEN"));
  } catch (const std::invalid_argument& e) {
    err << "actpermoma-server: " << e.what() << "\n" << serverUsage();
    return 2;
  }
  if (command.help) {
    out << serverUsage();
    return 0;
  }
  // Signals are waited for here, not handled asynchronously: block them before the server's
  // threads start (they inherit the mask), then sigwait.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  server::ApiContext api;
  api.info = {"0.1.0", experiments::buildCommit()};
  api.scenes = std::make_shared<server::SceneRegistry>(std::make_shared<SimSceneSource>());
  // The reachability map is loaded with the first episode ($APM_REACHABILITY or the cache).
  const char* map_env = std::getenv("APM_REACHABILITY");
  const std::string map_path = map_env ? map_env : kDefaultReachabilityPath;
  api.episodes = std::make_shared<server::EpisodeManager>(
      std::make_shared<SimEpisodeBackend>([map_path, &err] { return makeEpisodeRunner(map_path, err); }),
      server::EpisodeManagerConfig{command.config.threads, 8, 200});
  server::HttpServer http(command.config, server::makeApiRouter(api));
  try {
    http.start();
  } catch (const std::runtime_error& e) {
    err << "actpermoma-server: " << e.what() << "\n";
    return 1;
  }
  out << "actpermoma-server: listening; open http://" << command.config.host << ":" << http.port()
      << (command.config.token.empty() ? "" : "  (mutating endpoints need the bearer token)")
      << std::endl;
  int received = 0;
  sigwait(&signals, &received);
  out << "actpermoma-server: " << (received == SIGINT ? "SIGINT" : "SIGTERM")
      << ", shutting down" << std::endl;
  http.stop();
  return 0;
}

}  // namespace apm::app
