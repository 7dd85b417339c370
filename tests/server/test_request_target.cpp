// The request line's target as a path and a query: decoded, and refused (400) where the decoded
// form could mean what the encoded one did not.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apm/server/api_error.hpp"
#include "apm/server/request_target.hpp"

namespace apm::server {
namespace {

int statusOf(const std::string& target) {
  try {
    (void)parseRequestTarget(target);
  } catch (const ApiError& e) {
    EXPECT_NO_THROW((void)nlohmann::json(e.what()).dump()) << "the message must be UTF-8";
    return e.status();
  }
  return 200;
}

TEST(RequestTarget, DecodesPathAndQuery) {
  const RequestTarget t = parseRequestTarget("/api/scenes/scene-1/pick?u=3&name=a%20b+c&flag");
  EXPECT_EQ(t.path, "/api/scenes/scene-1/pick");
  EXPECT_EQ(t.query.at("u"), "3");
  EXPECT_EQ(t.query.at("name"), "a b c");
  EXPECT_EQ(t.query.at("flag"), "");
  EXPECT_EQ(parseRequestTarget("/caf%C3%A9").path, "/caf\xC3\xA9");  // UTF-8 is fine
  EXPECT_EQ(parseRequestTarget("/%2e%2e/x").path, "/../x");  // static files refuse it themselves
}

TEST(RequestTarget, RefusesNulEncodedSeparatorsAndBytesThatAreNotUtf8) {
  for (const char* bad : {"/api/%ff", "/api/%C3", "/api/x?q=%ff", "/api/x?%fe=1", "/api/%00",
                          "/api/a%2fb", "/api/a%2Fb", "/api/a%5cb", "/api/a%5Cb", "/api/%zz",
                          "/api/%4", "x", "*", "http://elsewhere/api/health", ""})
    EXPECT_EQ(statusOf(bad), 400) << bad;
  EXPECT_EQ(statusOf(std::string("/api/a\0b", 8)), 400);
  EXPECT_EQ(statusOf("/api/x?q=%2F"), 200);  // a separator in a query value separates nothing
}

TEST(RequestTarget, TheMessageQuotesTheTargetSanitised) {
  try {
    (void)parseRequestTarget("/api/\xff\xfe%ff");
    FAIL() << "no error";
  } catch (const ApiError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("\xEF\xBF\xBD"), std::string::npos) << message;  // U+FFFD
    EXPECT_NO_THROW((void)nlohmann::json(message).dump());
  }
}

}  // namespace
}  // namespace apm::server
