#pragma once
// actpermoma-server: the planning server's command line.
//   --host ADDR (127.0.0.1)  --port N (8080; 0 = any free port)  --threads N (2; I/O and episodes)
//   --db FILE (out/server/actpermoma.sqlite; sweep results beside it)  --web DIR  --token T (or
//   $APM_TOKEN)  --reachability FILE  --models DIR  --sweep-threads N
//   who may use it: --allowed-hosts LIST  --allowed-origins LIST  --insecure
//   limits (serverUsage() has the defaults): --max-connections N  --max-websockets N
//   --max-websockets-per-origin N  --header-timeout S  --read-timeout S  --ws-stall-timeout S
//   --manual-idle-timeout S  --max-scenes N
// It prints the URL to open, serves until SIGINT or SIGTERM, then shuts down gracefully.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "apm/server/server_config.hpp"

namespace apm::app {

inline constexpr const char* kDefaultServerDb = "out/server/actpermoma.sqlite";

struct ServerCommand {
  server::ServerConfig config;  // where it listens, who may use it, the HTTP and WebSocket caps
  int ws_stall_timeout_s = 10;      // a WebSocket taking nothing while its queue overflows goes
  int manual_idle_timeout_s = 600;  // a paused episode nobody steps is stopped
  std::size_t max_scenes = 10000;   // scenes kept; past it the oldest no episode names goes
  std::filesystem::path db = kDefaultServerDb;  // the server's database
  std::filesystem::path reachability;           // empty: found by DataPaths
  std::filesystem::path models;                 // the models folder; empty: found by DataPaths
  unsigned sweep_threads = 0;                   // 0: every core
  bool web_given = false;                       // --web on the command line
  bool help = false;
  // Sweep results go to their own file beside the database ("x.sqlite" -> "x-results.sqlite"),
  // in actpermoma-sweep's format, so its report command reads what the server ran.
  [[nodiscard]] std::filesystem::path resultsDb() const;
};

// Throws std::invalid_argument naming the flag for a bad value or an unknown flag.
[[nodiscard]] ServerCommand parseServerCommand(const std::vector<std::string>& args,
                                               const char* env_token);

[[nodiscard]] std::string serverUsage();

// Blocks until SIGINT/SIGTERM (which it blocks in the calling thread and the server's threads
// and waits for); returns the exit code.
int runServerCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace apm::app
