#pragma once
// actpermoma-server: the planning server's command line.
//   --host ADDR (127.0.0.1)  --port N (8080; 0 = any free port)  --threads N (2; I/O and episodes)
//   --web DIR (the UI's files; default: the built-in index page)  --token T (or $APM_TOKEN)
// It prints the URL to open, serves until SIGINT or SIGTERM, then shuts down gracefully.
#include <iosfwd>
#include <string>
#include <vector>

#include "apm/server/server_config.hpp"

namespace apm::app {

struct ServerCommand {
  server::ServerConfig config;
  bool help = false;
};

// Throws std::invalid_argument naming the flag for a bad value or an unknown flag.
[[nodiscard]] ServerCommand parseServerCommand(const std::vector<std::string>& args,
                                               const char* env_token);

[[nodiscard]] std::string serverUsage();

// Blocks until SIGINT/SIGTERM (which it blocks in the calling thread and the server's threads
// and waits for); returns the exit code.
int runServerCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace apm::app
