#pragma once
// What the planning server is started with: where it listens, its limits and where its files
// are. Every limit is explicit, so a slow or hostile client costs a bounded amount.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace apm::server {

struct ServerConfig {
  std::string host = "127.0.0.1";    // loopback unless asked: the API can move a robot
  int port = 8080;                   // 0: any free port (the bound one is printed)
  int threads = 2;                   // I/O threads
  std::string web_dir;               // static files (the UI); empty: the built-in index page
  std::string token;                 // non-empty: mutating endpoints need "Bearer <token>"
  std::size_t body_limit_bytes = 1 << 20;  // larger request bodies get 413
  int read_timeout_s = 30;           // a request must arrive within this
  int max_sessions = 64;             // further connections are refused (503) until one closes
  // Empty when usable; otherwise what is wrong, naming the field.
  [[nodiscard]] std::string validate() const;
};

// Reads the fields present in `j` over the defaults; throws std::invalid_argument naming the
// field for a wrong type, an unknown field or a value validate() rejects.
[[nodiscard]] ServerConfig serverConfigFromJson(const nlohmann::json& j);

}  // namespace apm::server
