// actpermoma-server's command line, and the real executable: started on a free port it prints
// the URL, answers over HTTP, and shuts down cleanly on SIGTERM.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../experiments/temp_dir.hpp"
#include "../server/http_client.hpp"
#include "apm/app/server_command.hpp"
#include "server_process.hpp"

namespace apm::app {
namespace {

TEST(ServerCommand, FlagsEnvironmentTokenAndErrors) {
  ServerCommand c =
      parseServerCommand({"--port", "0", "--host", "0.0.0.0", "--threads", "3", "--insecure"}, nullptr);
  EXPECT_EQ(c.config.port, 0);
  EXPECT_EQ(c.config.host, "0.0.0.0");
  EXPECT_EQ(c.config.threads, 3);
  EXPECT_EQ(c.config.token, "");
  EXPECT_EQ(parseServerCommand({}, "from-env").config.token, "from-env");
  EXPECT_EQ(parseServerCommand({"--token", "flag"}, "from-env").config.token, "flag");
  EXPECT_EQ(parseServerCommand({}, nullptr).config.port, 8080);
  EXPECT_TRUE(parseServerCommand({"--help"}, nullptr).help);
  EXPECT_THROW((void)parseServerCommand({"--port", "70000"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--threads", "0"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--database", "x"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--db", ""}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--sweep-threads", "0"}, nullptr), std::invalid_argument);
  const ServerCommand d = parseServerCommand({"--db", "data/x.sqlite", "--sweep-threads", "3"}, nullptr);
  EXPECT_EQ(d.db, "data/x.sqlite");
  EXPECT_EQ(d.resultsDb(), "data/x-results.sqlite");
  EXPECT_EQ(d.sweep_threads, 3U);
  EXPECT_EQ(parseServerCommand({}, nullptr).db, kDefaultServerDb);
  EXPECT_THROW((void)parseServerCommand({"serve"}, nullptr), std::invalid_argument);
}

TEST(ServerCommand, BeyondLoopbackWithoutATokenIsRefusedUnlessInsecure) {
  try {
    (void)parseServerCommand({"--host", "0.0.0.0"}, nullptr);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--insecure"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)parseServerCommand({"--host", "0.0.0.0", "--token", "t"}, nullptr));
  EXPECT_NO_THROW((void)parseServerCommand({"--host", "0.0.0.0"}, "from-env"));
  EXPECT_TRUE(parseServerCommand({"--host", "0.0.0.0", "--insecure"}, nullptr).config.insecure);
}

TEST(ServerCommand, WhoMayUseItAndTheLimits) {
  const ServerCommand c = parseServerCommand(
      {"--allowed-hosts", "robot.local, proxy:443", "--allowed-origins", "https://ui.example",
       "--max-connections", "10", "--max-websockets", "6", "--max-websockets-per-origin", "3",
       "--header-timeout", "4", "--read-timeout", "20", "--ws-stall-timeout", "7",
       "--manual-idle-timeout", "90", "--max-scenes", "50"},
      nullptr);
  EXPECT_EQ(c.config.allowed_hosts, (std::vector<std::string>{"robot.local", "proxy:443"}));
  EXPECT_EQ(c.config.allowed_origins, (std::vector<std::string>{"https://ui.example"}));
  EXPECT_EQ(c.config.max_http_connections, 10);
  EXPECT_EQ(c.config.max_websockets, 6);
  EXPECT_EQ(c.config.max_websockets_per_origin, 3);
  EXPECT_EQ(c.config.header_timeout_s, 4);
  EXPECT_EQ(c.config.read_timeout_s, 20);
  EXPECT_EQ(c.ws_stall_timeout_s, 7);
  EXPECT_EQ(c.manual_idle_timeout_s, 90);
  EXPECT_EQ(c.max_scenes, 50U);
  const ServerCommand d = parseServerCommand({}, nullptr);
  EXPECT_EQ(d.config.max_http_connections, 64);
  EXPECT_TRUE(d.config.allowed_hosts.empty());
  EXPECT_THROW((void)parseServerCommand({"--allowed-hosts", "a,,b"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--allowed-origins", "ui.example"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--header-timeout", "40"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--max-websockets", "2", "--max-websockets-per-origin", "3"}, nullptr),
               std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"--max-connections", "0"}, nullptr), std::invalid_argument);
}

TEST(ServerExecutable, PrintsTheUrlAnswersAndStopsOnSigterm) {
  apm::test::TempDir dir;
  test::ServerProcess server({"--port", "0", "--db", (dir / "server.sqlite").string(),
                              "--reachability", test::smallMapPath()});
  ASSERT_NE(server.port(), 0);
  EXPECT_NE(server.line().find("database " + (dir / "server.sqlite").string()), std::string::npos);
  const auto health = server::test::request(server.port(), "GET", "/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_NE(health.body.find("\"status\":\"ok\""), std::string::npos);
  EXPECT_NE(health.body.find("server.sqlite"), std::string::npos);
  const int status = server.signalAndWait(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(server.line().find("SIGTERM, shutting down"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "server-results.sqlite"));
}

TEST(ServerExecutable, StoppedDuringItsFirstMapBuildItExitsWithoutWaitingForIt) {
  apm::test::TempDir dir;
  // A map file that does not exist yet: the server starts building it (minutes) in the background.
  test::ServerProcess server({"--port", "0", "--db", (dir / "server.sqlite").string(),
                              "--reachability", (dir / "map.bin").string()});
  ASSERT_NE(server.port(), 0);
  const auto busy = server::test::request(server.port(), "POST", "/api/episodes",
                                          R"({"scene": {"kind": "simple", "seed": 1}})");
  EXPECT_EQ(busy.status, 503) << busy.body;
  EXPECT_NE(busy.body.find("still loading"), std::string::npos);
  const int status = server.signalAndWait(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::string said;
  for (std::string line = server.line(); !line.empty(); line = server.line()) said += line;
  EXPECT_NE(said.find("stopped while the reachability map was being built"), std::string::npos) << said;
}

TEST(ServerExecutable, ARefusedDatabaseIsAnErrorNamingIt) {
  apm::test::TempDir dir;
  const auto notes = dir / "notes.txt";
  std::ofstream(notes) << "my notes\n";
  test::ServerProcess server({"--port", "0", "--db", notes.string()});
  EXPECT_EQ(server.port(), 0);
  const int status = server.signalAndWait(0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

}  // namespace
}  // namespace apm::app
