// The token as a client presents it: the bearer header anywhere, the query only where allowed.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "apm/server/bearer_token.hpp"

namespace apm::server {
namespace {

TEST(BearerToken, TheHeaderAnywhereTheQueryOnlyWhereAllowed) {
  const std::map<std::string, std::string> none;
  const std::map<std::string, std::string> query{{"access_token", "s3cret"}};
  EXPECT_TRUE(tokenPresented("s3cret", "Bearer s3cret", none, false));
  EXPECT_FALSE(tokenPresented("s3cret", "Bearer s3cre", none, false));
  EXPECT_FALSE(tokenPresented("s3cret", "Bearer s3cret2", none, false));
  EXPECT_FALSE(tokenPresented("s3cret", "bearer s3cret", none, false));
  EXPECT_FALSE(tokenPresented("s3cret", "s3cret", none, false));
  EXPECT_FALSE(tokenPresented("s3cret", "", none, true));
  EXPECT_TRUE(tokenPresented("s3cret", "", query, true));
  EXPECT_FALSE(tokenPresented("s3cret", "", query, false));
  EXPECT_FALSE(tokenPresented("s3cret", "", {{"access_token", ""}}, true));
}

TEST(BearerToken, ConstantTimeEqualIsEquality) {
  EXPECT_TRUE(constantTimeEqual("", ""));
  EXPECT_TRUE(constantTimeEqual("abc", "abc"));
  EXPECT_FALSE(constantTimeEqual("abc", "abd"));
  EXPECT_FALSE(constantTimeEqual("abc", "ab"));
  EXPECT_FALSE(constantTimeEqual(std::string("a\0b", 3), std::string("a\0c", 3)));
}

}  // namespace
}  // namespace apm::server
