#pragma once
// Which sites may talk to the server. A web page elsewhere can make a browser send requests to
// 127.0.0.1 (a form's POST, a WebSocket) or, after DNS rebinding, to its own name that now points
// here; the Host and Origin headers give both away.
//   Host    must name this server: 127.0.0.1, localhost or [::1] with the bound port, the bound
//           address with it, or an entry of allowed_hosts ("name" for any port, "name:port" for
//           that one). Missing or given twice: 400; another name: 421.
//   Origin  on a state-changing request (any method but GET, HEAD and OPTIONS) or a WebSocket
//           upgrade, when present, must be the Host's own ("http://" or "https://" + Host) or an
//           entry of allowed_origins: 403 otherwise ("null" included). Clients that send none
//           (curl, scripts) are not browsers, and pass.
// Names compare without regard to case. Every refusal is an ApiError quoting the header
// sanitised.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apm::server {

struct ServerConfig;

class SitePolicy {
 public:
  // The bind address and the lists from the config, with the port actually bound.
  SitePolicy(const ServerConfig& config, std::uint16_t bound_port);

  // Throws ApiError 400 / 421; returns the Host's value (lower case) otherwise.
  [[nodiscard]] std::string checkHost(const std::vector<std::string_view>& host_headers) const;
  // Throws ApiError 403. `host` as checkHost returned it.
  void checkOrigin(std::string_view method, bool upgrade, const std::optional<std::string>& origin,
                   const std::string& host) const;

  // Whether the method changes state (and so needs a trusted Origin).
  [[nodiscard]] static bool changesState(std::string_view method);

 private:
  [[nodiscard]] bool hostAllowed(const std::string& host) const;

  std::uint16_t port_;
  std::vector<std::string> names_;  // answer with the bound port (or none when it is 80)
  std::vector<std::string> extra_hosts_;  // allowed_hosts, lower case
  std::vector<std::string> extra_origins_;  // allowed_origins, lower case, no trailing '/'
};

}  // namespace apm::server
