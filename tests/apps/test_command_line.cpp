#include <gtest/gtest.h>

#include <map>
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

// Each command of a multi-command tool takes only its own options: an option of another command
// is an error naming both, never silently ignored.
TEST(CommandLine, CommandsRejectOptionsTheyDoNotUse) {
  const std::map<std::string, CommandOptions> commands = {
      {"demo", {{"seed", "arc-deg"}, {"noise"}}},
      {"episode", {{"seed", "criterion"}, {"noise"}}},
  };
  const auto cl = parseCommandLine({"episode", "--seed", "3", "--noise"}, commands);
  EXPECT_EQ(cl.command, "episode");
  EXPECT_TRUE(hasSwitch(cl, "noise"));
  try {
    (void)parseCommandLine({"episode", "--noise", "--arc-deg", "30"}, commands);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--arc-deg is not an option of 'episode' (it is one of demo)");
  }
  EXPECT_THROW((void)parseCommandLine({"demo", "--criterion", "physical"}, commands),
               std::invalid_argument);
  EXPECT_THROW((void)parseCommandLine({"episode", "--colour", "red"}, commands),
               std::invalid_argument);
  EXPECT_TRUE(hasSwitch(parseCommandLine({"demo", "--help"}, commands), "help"));
  EXPECT_THROW((void)parseCommandLine({"fly", "--seed", "1"}, commands), std::invalid_argument);
}

}  // namespace
}  // namespace apm::app
