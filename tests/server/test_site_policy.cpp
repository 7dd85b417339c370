// Who may talk to the server (site_policy.hpp): the Host must name it, a state change or a
// WebSocket must come from its own Origin or a listed one; and beyond loopback it needs a token.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apm/server/api_error.hpp"
#include "apm/server/server_config.hpp"
#include "apm/server/site_policy.hpp"

namespace apm::server {
namespace {

int hostStatus(const SitePolicy& p, std::vector<std::string_view> hosts) {
  try {
    (void)p.checkHost(hosts);
  } catch (const ApiError& e) {
    return e.status();
  }
  return 200;
}

int originStatus(const SitePolicy& p, const char* method, std::optional<std::string> origin,
                 const std::string& host = "127.0.0.1:8080", bool upgrade = false) {
  try {
    p.checkOrigin(method, upgrade, origin, host);
  } catch (const ApiError& e) {
    return e.status();
  }
  return 200;
}

TEST(SitePolicy, HostsAreTheLoopbackNamesTheBoundAddressAndTheListed) {
  ServerConfig c;
  c.host = "10.1.2.3";
  c.token = std::string{"t"};  // beyond loopback
  c.allowed_hosts = {"robot.local", "proxy.example:443"};
  const SitePolicy p(c, 8080);
  for (const char* ok : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST:8080", "[::1]:8080",
                         "10.1.2.3:8080", "robot.local", "robot.local:9", "proxy.example:443"})
    EXPECT_EQ(hostStatus(p, {ok}), 200) << ok;
  for (const char* foreign : {"evil.example:8080", "127.0.0.1:8081", "127.0.0.1", "localhost:",
                              "proxy.example:80", "::1:8080", "", "127.0.0.1:8080/x", "a:b:c"})
    EXPECT_EQ(hostStatus(p, {foreign}), 421) << foreign;
  EXPECT_EQ(hostStatus(p, {}), 400);
  EXPECT_EQ(hostStatus(p, {"127.0.0.1:8080", "127.0.0.1:8080"}), 400);
  EXPECT_EQ(hostStatus(SitePolicy(ServerConfig{}, 80), {"localhost"}), 200);  // port 80 goes unsaid
  ServerConfig wildcard;
  wildcard.host = "0.0.0.0";
  wildcard.insecure = true;
  EXPECT_EQ(hostStatus(SitePolicy(wildcard, 8080), {"0.0.0.0:8080"}), 421);  // a wildcard is no name
}

TEST(SitePolicy, StateChangesAndUpgradesNeedTheirOwnOrAListedOrigin) {
  ServerConfig c;
  c.allowed_origins = {"https://ui.example:8443/"};
  const SitePolicy p(c, 8080);
  EXPECT_EQ(originStatus(p, "POST", std::nullopt), 200);  // curl and scripts send none
  EXPECT_EQ(originStatus(p, "POST", "http://127.0.0.1:8080"), 200);
  EXPECT_EQ(originStatus(p, "DELETE", "HTTP://127.0.0.1:8080/"), 200);
  EXPECT_EQ(originStatus(p, "POST", "https://ui.example:8443"), 200);
  for (const char* method : {"POST", "PUT", "PATCH", "DELETE", "PROPFIND"})
    EXPECT_EQ(originStatus(p, method, "http://evil.example"), 403) << method;
  EXPECT_EQ(originStatus(p, "POST", "null"), 403);
  EXPECT_EQ(originStatus(p, "POST", "http://127.0.0.1:8081"), 403);
  EXPECT_EQ(originStatus(p, "GET", "http://evil.example"), 200);  // it cannot read the answer
  EXPECT_EQ(originStatus(p, "GET", "http://evil.example", "127.0.0.1:8080", /*upgrade=*/true), 403);
  EXPECT_EQ(originStatus(p, "POST", "http://robot.local", "robot.local:80"), 200);  // default port
}

TEST(ServerConfigExposure, BeyondLoopbackNeedsATokenOrInsecure) {
  ServerConfig c;
  c.host = "0.0.0.0";
  EXPECT_NE(c.validate().find("no token is set"), std::string::npos) << c.validate();
  c.insecure = true;
  EXPECT_EQ(c.validate(), "");
  c.insecure = false;
  c.token = std::string{"t"};
  EXPECT_EQ(c.validate(), "");
  c.token.clear();
  c.host = "127.0.0.2";  // loopback
  EXPECT_EQ(c.validate(), "");
  c.host = "::1";
  EXPECT_EQ(c.validate(), "");
  EXPECT_FALSE(isLoopbackAddress("::"));
  EXPECT_TRUE(isLoopbackAddress("127.0.0.1"));
}

}  // namespace
}  // namespace apm::server
