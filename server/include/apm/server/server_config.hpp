#pragma once
// What the planning server is started with: where it listens, who may use it, its limits and
// where its files are. Every limit is explicit, so a slow or hostile client costs a bounded
// amount.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::server {

struct ServerConfig {
  // --- where it listens, and who may use it
  std::string host = "127.0.0.1";    // loopback unless asked: the API can move a robot
  int port = 8080;                   // 0: any free port (the bound one is printed)
  int threads = 2;                   // I/O threads
  std::string web_dir;               // static files (the UI); empty: the built-in index page
  // Non-empty: every route but GET /api/health, and /ws, needs "Authorization: Bearer <token>"
  // (or "?access_token=<token>" on a GET, HEAD or the WebSocket upgrade); static files do not.
  std::string token;
  // Host header values answered besides 127.0.0.1, localhost and [::1] with the port, and the
  // bound address: "name" (any port) or "name:port" (site_policy.hpp). Others get 421.
  std::vector<std::string> allowed_hosts;
  // Origins trusted to change state and open WebSockets besides the server's own, e.g.
  // "https://ui.example:8443". Others get 403.
  std::vector<std::string> allowed_origins;
  // Binding beyond loopback without a token is refused (anyone who can reach the port could
  // drive the robot) unless this is set.
  bool insecure = false;

  // --- limits
  std::size_t body_limit_bytes = 1 << 20;  // larger request bodies get 413
  int header_timeout_s = 10;         // a request's line and headers within this, else dropped
  int read_timeout_s = 30;           // the whole request (the body too) within this; and a
                                     // response must be taken within it
  int max_http_connections = 64;     // HTTP connections at once; past it 503
  int max_websockets = 32;           // WebSocket sessions at once; past it the upgrade is 503
  int max_websockets_per_origin = 16;  // of them from one Origin ("" for clients without one)

  // Empty when usable; otherwise what is wrong, naming the field.
  [[nodiscard]] std::string validate() const;
};

// Reads the fields present in `j` over the defaults; throws std::invalid_argument naming the
// field for a wrong type, an unknown field or a value validate() rejects.
[[nodiscard]] ServerConfig serverConfigFromJson(const nlohmann::json& j);

// Whether the address is a loopback one (127.0.0.0/8, ::1); false for a name or a wildcard.
[[nodiscard]] bool isLoopbackAddress(const std::string& host);

}  // namespace apm::server
