#include "apm/server/server_config.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange unincluded

#include <boost/asio/ip/address.hpp>

namespace apm::server {
namespace {

std::string range(const char* field, long long lo, long long hi) {
  return std::string(field) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]; ";
}

// Beyond loopback only with a token, or when told it is meant.
std::string exposureError(const ServerConfig& c) {
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(c.host, ec);
  if (ec) return {};  // not an address: start() says so
  if (address.is_loopback() || !c.token.empty() || c.insecure) return {};
  return "host " + c.host + " is reachable beyond this machine and no token is set, so anyone who "
         "can reach the port could drive the robot: set a token (--token or $APM_TOKEN), or "
         "insecure (--insecure) if that is meant; ";
}

}  // namespace

bool isLoopbackAddress(const std::string& host) {
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(host, ec);
  return !ec && address.is_loopback();
}

std::string ServerConfig::validate() const {
  std::string err;
  if (host.empty()) err += "host must not be empty; ";
  if (port < 0 || port > 65535) err += range("port", 0, 65535);
  if (threads < 1 || threads > 64) err += range("threads", 1, 64);
  if (body_limit_bytes < 1024 || body_limit_bytes > (std::size_t{1} << 30))
    err += "body_limit_bytes must be in [1024, 2^30]; ";
  if (read_timeout_s < 1 || read_timeout_s > 3600) err += range("read_timeout_s", 1, 3600);
  if (header_timeout_s < 1 || header_timeout_s > read_timeout_s)
    err += "header_timeout_s must be in [1, read_timeout_s]; ";
  if (max_http_connections < 1 || max_http_connections > 10000)
    err += range("max_http_connections", 1, 10000);
  if (max_websockets < 1 || max_websockets > 10000) err += range("max_websockets", 1, 10000);
  if (max_websockets_per_origin < 1 || max_websockets_per_origin > max_websockets)
    err += "max_websockets_per_origin must be in [1, max_websockets]; ";
  for (const auto& h : allowed_hosts)
    if (h.empty()) err += "allowed_hosts must not hold an empty name; ";
  for (const auto& o : allowed_origins)
    if (o.find("://") == std::string::npos)
      err += "allowed_origins entries are scheme://name[:port] (got '" + o + "'); ";
  err += exposureError(*this);
  return err;
}

ServerConfig serverConfigFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("server config: must be a JSON object");
  static const std::set<std::string> known{
      "host", "port", "threads", "web_dir", "token", "allowed_hosts", "allowed_origins", "insecure",
      "body_limit_bytes", "header_timeout_s", "read_timeout_s", "max_http_connections",
      "max_websockets", "max_websockets_per_origin"};
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw std::invalid_argument("server config: unknown field '" + key + "'");
  ServerConfig c;
  auto read = [&j](const char* field, auto& out) {
    const auto it = j.find(field);
    if (it == j.end()) return;
    using T = std::decay_t<decltype(out)>;
    bool ok = false;
    if constexpr (std::is_same_v<T, std::string>) ok = it->is_string();
    else if constexpr (std::is_same_v<T, bool>) ok = it->is_boolean();
    else if constexpr (std::is_same_v<T, std::vector<std::string>>)
      ok = it->is_array() && std::all_of(it->begin(), it->end(), [](const auto& e) { return e.is_string(); });
    else ok = it->is_number_integer();
    if (!ok) throw std::invalid_argument(std::string("server config: ") + field + " has the wrong type");
    out = it->template get<T>();
  };
  read("host", c.host);
  read("port", c.port);
  read("threads", c.threads);
  read("web_dir", c.web_dir);
  read("token", c.token);
  read("allowed_hosts", c.allowed_hosts);
  read("allowed_origins", c.allowed_origins);
  read("insecure", c.insecure);
  read("body_limit_bytes", c.body_limit_bytes);
  read("header_timeout_s", c.header_timeout_s);
  read("read_timeout_s", c.read_timeout_s);
  read("max_http_connections", c.max_http_connections);
  read("max_websockets", c.max_websockets);
  read("max_websockets_per_origin", c.max_websockets_per_origin);
  if (const auto err = c.validate(); !err.empty())
    throw std::invalid_argument("server config: " + err);
  return c;
}

}  // namespace apm::server
