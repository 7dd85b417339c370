#include "apm/server/site_policy.hpp"

#include <algorithm>
#include <cctype>

#include "apm/server/api_error.hpp"
#include "apm/server/server_config.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

struct Authority {
  std::string name;  // "localhost", "127.0.0.1", "[::1]"
  std::string port;  // digits, or empty when none was given
};

// "name", "name:port", "[v6]" or "[v6]:port"; nullopt for anything else.
std::optional<Authority> splitAuthority(std::string_view s) {
  Authority a;
  std::string_view rest;
  if (!s.empty() && s.front() == '[') {
    const std::size_t close = s.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    a.name = std::string(s.substr(0, close + 1));
    rest = s.substr(close + 1);
  } else {
    const std::size_t colon = s.find(':');
    if (colon != std::string_view::npos && s.find(':', colon + 1) != std::string_view::npos)
      return std::nullopt;  // an IPv6 address without brackets
    a.name = std::string(s.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view() : s.substr(colon);
  }
  if (!rest.empty()) {
    if (rest.front() != ':' || rest.size() == 1) return std::nullopt;
    a.port = std::string(rest.substr(1));
    if (!std::all_of(a.port.begin(), a.port.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return std::nullopt;
  }
  if (a.name.empty()) return std::nullopt;
  return a;
}

bool contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

std::string withoutTrailingSlash(std::string s) {
  while (!s.empty() && s.back() == '/') s.pop_back();
  return s;
}

}  // namespace

SitePolicy::SitePolicy(const ServerConfig& config, std::uint16_t bound_port)
    : port_(bound_port), names_{"127.0.0.1", "localhost", "[::1]"} {
  const std::string bound = lower(config.host);
  if (bound != "0.0.0.0" && bound != "::")  // a wildcard names no host
    names_.push_back(bound.find(':') == std::string::npos ? bound : "[" + bound + "]");
  for (const std::string& h : config.allowed_hosts) extra_hosts_.push_back(lower(h));
  for (const std::string& o : config.allowed_origins)
    extra_origins_.push_back(withoutTrailingSlash(lower(o)));
}

bool SitePolicy::changesState(std::string_view method) {
  return method != "GET" && method != "HEAD" && method != "OPTIONS";
}

bool SitePolicy::hostAllowed(const std::string& host) const {
  const auto a = splitAuthority(host);
  if (!a) return false;
  const bool our_port = a->port.empty() ? port_ == 80 : a->port == std::to_string(port_);
  if (our_port && contains(names_, a->name)) return true;
  // An entry "name:port" allows that pair; an entry "name" the name on any port.
  return contains(extra_hosts_, host) || contains(extra_hosts_, a->name);
}

std::string SitePolicy::checkHost(const std::vector<std::string_view>& host_headers) const {
  if (host_headers.empty()) throw ApiError(400, "bad_request", "the request has no Host header");
  if (host_headers.size() > 1)
    throw ApiError(400, "bad_request",
                   "the request gives Host " + std::to_string(host_headers.size()) + " times");
  const std::string host = lower(host_headers.front());
  if (!hostAllowed(host))
    throw ApiError(421, "misdirected_request",
                   "this server does not answer to Host '" + echoText(host) + "' (it answers to " +
                       names_.front() + ":" + std::to_string(port_) +
                       "; name others with --allowed-hosts)");
  return host;
}

void SitePolicy::checkOrigin(std::string_view method, bool upgrade,
                             const std::optional<std::string>& origin,
                             const std::string& host) const {
  if (!origin || (!upgrade && !changesState(method))) return;
  const std::string o = withoutTrailingSlash(lower(*origin));
  if (o == "http://" + host || o == "https://" + host) return;  // same origin
  const auto a = splitAuthority(host);  // an Origin leaves out its scheme's default port
  if (a && ((a->port == "80" && o == "http://" + a->name) ||
            (a->port == "443" && o == "https://" + a->name)))
    return;
  if (contains(extra_origins_, o)) return;
  throw ApiError(403, "forbidden",
                 "cross-site request refused: Origin '" + echoText(*origin) +
                     "' is not this server's (list trusted ones with --allowed-origins)");
}

}  // namespace apm::server
