#pragma once
// actpermoma-server: the planning server's command line.
//   --host ADDR (127.0.0.1)  --port N (8080; 0 = any free port)  --threads N (2; I/O and episodes)
//   --db FILE (out/server/actpermoma.sqlite; sweep results beside it)  --web DIR  --token T (or
//   $APM_TOKEN)  --reachability FILE  --models DIR  --sweep-threads N
// It prints the URL to open, serves until SIGINT or SIGTERM, then shuts down gracefully.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "apm/server/server_config.hpp"

namespace apm::app {

inline constexpr const char* kDefaultServerDb = "out/server/actpermoma.sqlite";

struct ServerCommand {
  server::ServerConfig config;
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
