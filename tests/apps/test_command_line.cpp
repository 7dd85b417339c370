#include <gtest/gtest.h>

#include <stdexcept>

#include "apm/app/command_line.hpp"

namespace apm::app {
namespace {

const std::vector<std::string> kFlags = {"seed", "out", "views"};

TEST(CommandLine, ParsesCommandFlagsAndSwitches) {
  const auto cl = parseCommandLine({"demo", "--seed", "7", "--out=x/y", "--help"}, kFlags, {"help"});
  EXPECT_EQ(cl.command, "demo");
  EXPECT_EQ(intFlag(cl, "seed", 0, 100), 7);
  EXPECT_EQ(stringFlag(cl, "out"), "x/y");
  EXPECT_TRUE(hasSwitch(cl, "help"));
  EXPECT_FALSE(intFlag(cl, "views", 1, 10).has_value());
}

TEST(CommandLine, RejectsMalformedInput) {
  EXPECT_THROW(parseCommandLine({"demo", "--bogus", "1"}, kFlags), std::invalid_argument);
  EXPECT_THROW(parseCommandLine({"demo", "--seed"}, kFlags), std::invalid_argument);
  EXPECT_THROW(parseCommandLine({"demo", "extra", "more"}, kFlags), std::invalid_argument);
  EXPECT_THROW(parseCommandLine({"--seed", "1", "--seed", "2"}, kFlags), std::invalid_argument);
  const auto cl = parseCommandLine({"--seed", "12x", "--views", "1000"}, kFlags);
  EXPECT_THROW(intFlag(cl, "seed", 0, 100), std::invalid_argument);
  EXPECT_THROW(intFlag(cl, "views", 1, 64), std::invalid_argument);
  const auto cl2 = parseCommandLine({"--views", "nan"}, kFlags);
  EXPECT_THROW(doubleFlag(cl2, "views", 0.0, 1.0), std::invalid_argument);
}

TEST(CommandLine, ErrorMessagesNameTheFlag) {
  const auto cl = parseCommandLine({"--views", "0"}, kFlags);
  try {
    (void)intFlag(cl, "views", 1, 64);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--views"), std::string::npos);
  }
}

}  // namespace
}  // namespace apm::app
