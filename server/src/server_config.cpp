#include "apm/server/server_config.hpp"

#include <set>
#include <stdexcept>

namespace apm::server {

std::string ServerConfig::validate() const {
  std::string err;
  if (host.empty()) err += "host must not be empty; ";
  if (port < 0 || port > 65535) err += "port must be in [0, 65535]; ";
  if (threads < 1 || threads > 64) err += "threads must be in [1, 64]; ";
  if (body_limit_bytes < 1024 || body_limit_bytes > (std::size_t{1} << 30))
    err += "body_limit_bytes must be in [1024, 2^30]; ";
  if (read_timeout_s < 1 || read_timeout_s > 3600) err += "read_timeout_s must be in [1, 3600]; ";
  if (max_sessions < 1 || max_sessions > 10000) err += "max_sessions must be in [1, 10000]; ";
  return err;
}

ServerConfig serverConfigFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("server config: must be a JSON object");
  static const std::set<std::string> known{"host", "port", "threads", "web_dir", "token",
                                           "body_limit_bytes", "read_timeout_s", "max_sessions"};
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw std::invalid_argument("server config: unknown field '" + key + "'");
  ServerConfig c;
  auto read = [&j](const char* field, auto& out) {
    const auto it = j.find(field);
    if (it == j.end()) return;
    using T = std::decay_t<decltype(out)>;
    const bool ok = std::is_same_v<T, std::string> ? it->is_string() : it->is_number_integer();
    if (!ok) throw std::invalid_argument(std::string("server config: ") + field + " has the wrong type");
    out = it->template get<T>();
  };
  read("host", c.host);
  read("port", c.port);
  read("threads", c.threads);
  read("web_dir", c.web_dir);
  read("token", c.token);
  read("body_limit_bytes", c.body_limit_bytes);
  read("read_timeout_s", c.read_timeout_s);
  read("max_sessions", c.max_sessions);
  if (const auto err = c.validate(); !err.empty())
    throw std::invalid_argument("server config: " + err);
  return c;
}

}  // namespace apm::server
