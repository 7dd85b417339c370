// actpermoma-server's command line, and the real executable: started on a free port it prints
// the URL, answers over HTTP, and shuts down cleanly on SIGTERM.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "../server/http_client.hpp"
#include "apm/app/server_command.hpp"

namespace apm::app {
namespace {

TEST(ServerCommand, FlagsEnvironmentTokenAndErrors) {
  ServerCommand c = parseServerCommand({"--port", "0", "--host", "0.0.0.0", "--threads", "3"}, nullptr);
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
  EXPECT_THROW((void)parseServerCommand({"--db", "x"}, nullptr), std::invalid_argument);
  EXPECT_THROW((void)parseServerCommand({"serve"}, nullptr), std::invalid_argument);
}

TEST(ServerExecutable, PrintsTheUrlAnswersAndStopsOnSigterm) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    execl(APM_SERVER_BINARY, APM_SERVER_BINARY, "--port", "0", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* from_server = fdopen(out[0], "r");
  char line[512] = {};
  ASSERT_NE(fgets(line, sizeof line, from_server), nullptr);
  const std::string first(line);
  const auto at = first.find("http://127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << first;
  const int port = std::stoi(first.substr(at + 17));
  const auto health = server::test::request(static_cast<std::uint16_t>(port), "GET", "/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_NE(health.body.find("\"status\":\"ok\""), std::string::npos);
  kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_NE(fgets(line, sizeof line, from_server), nullptr);
  EXPECT_NE(std::string(line).find("SIGTERM, shutting down"), std::string::npos);
  fclose(from_server);
}

}  // namespace
}  // namespace apm::app
