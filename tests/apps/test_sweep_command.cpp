#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include "apm/app/sweep_command.hpp"
#include "apm/experiments/result_store.hpp"

namespace apm::app {
namespace {

namespace fs = std::filesystem;
namespace ex = apm::experiments;

class SweepCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "apm_sweep_cmd_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the command with an episode function that counts its calls.
  int run(const std::vector<std::string>& args, std::atomic<bool>* stop = nullptr) {
    out_.str("");
    err_.str("");
    return runSweepCommand(args, episode_, out_, err_, stop);
  }
  std::string db() const { return (dir_ / "r.db").string(); }

  fs::path dir_;
  std::ostringstream out_;
  std::ostringstream err_;
  std::atomic<int> calls_{0};
  ex::EpisodeFunction episode_ = [this](const ex::EpisodeSpec& s) {
    ++calls_;
    ex::EpisodeResult r;
    r.spec = s;
    r.outcome = s.seed % 3 == 0 ? ex::EpisodeOutcome::Success : ex::EpisodeOutcome::Abort;
    r.views = static_cast<int>(s.seed) + 1;
    r.base_distance_m = 0.5 * static_cast<double>(s.seed);
    r.config_json = "{}";
    return r;
  };
};

TEST_F(SweepCommandTest, BadArgumentsExitWith2AndNameTheArgument) {
  const std::string d = db();
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const Case cases[] = {
      {{"frobnicate"}, "unknown command 'frobnicate'"},
      {{"--db", d, "run"}, "unknown command '--db'"},
      {{"run", "--episodes", "3"}, "needs --db"},
      {{"run", "--db", d}, "--episodes"},
      {{"run", "--db", d, "--episodes", "0"}, "--episodes: 0 is outside"},
      {{"run", "--db", d, "--episodes", "-4"}, "--episodes"},
      {{"run", "--db", d, "--episodes", "ten"}, "--episodes: 'ten' is not an integer"},
      {{"run", "--db", d, "--episodes", "3", "--episodes", "4"}, "--episodes given twice"},
      {{"run", "--db", d, "--episodes", "3", "--policies", "naive,vgn"}, "--policies: unknown policy 'vgn'"},
      {{"run", "--db", d, "--episodes", "3", "--policies", ""}, "--policies: empty value"},
      {{"run", "--db", d, "--episodes", "3", "--scenes", "simple,kitchen"}, "--scenes: unknown scene kind 'kitchen'"},
      {{"run", "--db", d, "--episodes", "3", "--quality", "0.7,abc"}, "--quality: 'abc' is not a number"},
      {{"run", "--db", d, "--episodes", "3", "--quality", "1.5"}, "--quality: 1.5 is outside"},
      {{"run", "--db", d, "--episodes", "3", "--quality", "0.7,,0.9"}, "--quality: empty value"},
      {{"run", "--db", d, "--episodes", "3", "--stable-window", "0"}, "--stable-window"},
      {{"run", "--db", d, "--episodes", "3", "--stable-window", "2.5"}, "--stable-window: '2.5' is not an integer"},
      {{"run", "--db", d, "--episodes", "3", "--ig-weight", "-1"}, "--ig-weight"},
      {{"run", "--db", d, "--episodes", "3", "--momentum", "nan"}, "--momentum"},
      {{"run", "--db", d, "--episodes", "3", "--threads", "0"}, "--threads"},
      {{"run", "--db", d, "--episodes", "3", "--seed-start", "x"}, "--seed-start"},
      {{"run", "--db", d, "--episodes", "3", "--bogus", "1"}, "unknown option --bogus"},
      {{"run", "--db", d, "--episodes", "3", "--dry-run=yes"}, "--dry-run takes no value"},
      {{"run", "--db", d, "--episodes"}, "--episodes needs a value"},
      {{"run", "--db", d, "--episodes", "3", "--quality"}, "--quality needs a value"},
      {{"run", "--db", d, "--episodes", "3", "--quality", "0.7", "--quality", "x"}, "--quality: 'x' is not a number"},
      {{"run", "--db", d, "--episodes", "3", "--exec-check", "on,yes"}, "--exec-check: 'yes' (expected on or off)"},
      {{"run", "--db", d, "--episodes", "3", "--table-check", "1"}, "--table-check: '1' (expected on or off)"},
      {{"report", "--db", d}, "needs --out"},
      {{"status", "--db", d, "--episodes", "3"}, "unknown option --episodes"},
      {{"status"}, "needs --db"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(run(c.args), 2) << c.expect;
    EXPECT_NE(err_.str().find(c.expect), std::string::npos)
        << "want '" << c.expect << "' in: " << err_.str();
  }
  EXPECT_EQ(run({}), 2);
  EXPECT_NE(err_.str().find("usage:"), std::string::npos);
  EXPECT_EQ(calls_, 0);
  EXPECT_FALSE(fs::exists(d));  // nothing was created by a rejected command line
}

TEST_F(SweepCommandTest, HelpGoesToOut) {
  EXPECT_EQ(run({"--help"}), 0);
  EXPECT_NE(out_.str().find("usage: actpermoma-sweep"), std::string::npos);
  EXPECT_EQ(run({"run", "--help"}), 0);
  EXPECT_NE(out_.str().find("--stable-window"), std::string::npos);
}

TEST_F(SweepCommandTest, DryRunPrintsThePlanAndCreatesNothing) {
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "5", "--policies", "actpermoma", "--scenes",
                 "complex", "--quality", "0.7,0.9", "--momentum", "0,700", "--seed-start", "10",
                 "--dry-run"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("plan: 25 episodes = 5 cells x 1 scene kind x 5 seeds (seeds 10..14)"),
            std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("cells: actpermoma, actpermoma q=0.7, actpermoma q=0.9, "
                            "actpermoma momentum=0, actpermoma momentum=700"),
            std::string::npos)
      << out_.str();
  EXPECT_EQ(calls_, 0);
  EXPECT_FALSE(fs::exists(db()));
  // Override flags may be repeated (other flags may not).
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "1", "--policies", "actpermoma", "--scenes",
                 "simple", "--ig-weight", "3", "--ig-weight=0.2", "--quality", "0.9", "--dry-run"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("cells: actpermoma, actpermoma q=0.9, actpermoma w_ig=3, actpermoma w_ig=0.2"),
            std::string::npos)
      << out_.str();
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "1", "--policies", "actpermoma", "--scenes",
                 "simple", "--grasp-choices", "best_quality_reachable", "--dry-run"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("cells: actpermoma, actpermoma choice=best_quality_reachable"),
            std::string::npos)
      << out_.str();
  EXPECT_NE(run({"run", "--db", db(), "--episodes", "1", "--grasp-choices", "quality",
                 "--dry-run"}),
            0);
  EXPECT_NE(err_.str().find("grasp-choices"), std::string::npos) << err_.str();
  // Defaults: Table II's four policies on all three scene kinds.
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "2", "--dry-run"}), 0);
  EXPECT_NE(out_.str().find("plan: 24 episodes = 4 cells x 3 scene kinds x 2 seeds"), std::string::npos)
      << out_.str();
}

TEST_F(SweepCommandTest, RunStatusReportAndResume) {
  const std::vector<std::string> cmd = {"run", "--db", db(), "--episodes", "5", "--policies",
                                        "naive,actpermoma", "--scenes", "simple,complex",
                                        "--stable-window", "5", "--threads", "2"};
  ASSERT_EQ(run(cmd), 0) << err_.str();
  // 4 cells (naive, naive n_stab=5, actpermoma, actpermoma n_stab=5) x 2 scene kinds x 5 seeds.
  EXPECT_EQ(calls_, 40);
  EXPECT_NE(out_.str().find("stored 40 new episodes"), std::string::npos) << out_.str();
  EXPECT_NE(err_.str().find("40/40"), std::string::npos) << err_.str();  // the final progress line

  ASSERT_EQ(run(cmd), 0);
  EXPECT_EQ(calls_, 40);  // everything was stored: nothing runs again
  EXPECT_NE(out_.str().find("stored 0 new episodes, skipped 40 already stored"), std::string::npos)
      << out_.str();

  std::vector<std::string> dry = cmd;
  dry.emplace_back("--dry-run");
  ASSERT_EQ(run(dry), 0);
  EXPECT_NE(out_.str().find(": 40, to run: 0"), std::string::npos) << out_.str();

  ASSERT_EQ(run({"status", "--db", db()}), 0);
  EXPECT_NE(out_.str().find("40 episodes in 8 cells"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("naive n_stab=5"), std::string::npos) << out_.str();

  const fs::path out_dir = dir_ / "report";
  ASSERT_EQ(run({"report", "--db", db(), "--out", out_dir.string()}), 0) << err_.str();
  for (const char* f : {"episodes.csv", "summary.csv", "results.md", "configs.json", "rates.svg"})
    EXPECT_TRUE(fs::is_regular_file(out_dir / f)) << f;
  std::ifstream md(out_dir / "results.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("## Simple scenes"), std::string::npos);
  EXPECT_NE(text.str().find("| naive | 5 | 40.0 [11.8, 76.9] |"), std::string::npos) << text.str();
}

TEST_F(SweepCommandTest, StopFlagKeepsFinishedEpisodesAndExits130) {
  std::atomic<bool> stop{true};  // as if Ctrl-C came before the first episode
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "3", "--policies", "naive", "--scenes", "simple"}, &stop),
            130);
  EXPECT_NE(out_.str().find("stopped: kept 0 finished episodes, 3 not started"), std::string::npos)
      << out_.str();
  EXPECT_EQ(calls_, 0);
  stop = false;
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "3", "--policies", "naive", "--scenes", "simple"}, &stop),
            0);
  EXPECT_EQ(calls_, 3);
}

TEST_F(SweepCommandTest, FailedEpisodesAreReportedWithExit1) {
  episode_ = [](const ex::EpisodeSpec& s) -> ex::EpisodeResult {
    if (s.seed == 1) throw std::runtime_error("bullet diverged");
    ex::EpisodeResult r;
    r.spec = s;
    return r;
  };
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "3", "--policies", "random", "--scenes", "complex"}), 1);
  EXPECT_NE(err_.str().find("failed: cell 'random', scene complex, seed 1: bullet diverged"),
            std::string::npos)
      << err_.str();
  EXPECT_NE(out_.str().find("stored 2 new episodes"), std::string::npos) << out_.str();
}

TEST_F(SweepCommandTest, DatabaseErrorsExit1WithThePath) {
  EXPECT_EQ(run({"report", "--db", db(), "--out", (dir_ / "out").string()}), 1);
  EXPECT_NE(err_.str().find(db()), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(db()));  // report does not create a database
  {
    std::ofstream f(db());
    f << "not a database at all, just some text that is long enough to have a header........";
  }
  EXPECT_EQ(run({"status", "--db", db()}), 1);
  EXPECT_NE(err_.str().find(db()), std::string::npos) << err_.str();
  EXPECT_EQ(run({"run", "--db", db(), "--episodes", "1"}), 1);
  EXPECT_NE(err_.str().find("not a database"), std::string::npos) << err_.str();
  EXPECT_EQ(calls_, 0);
}

TEST(SweepSignalHandler, FirstSignalStopsSecondExits) {
  // In a child: the handler is process-wide and the second signal ends the process.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    static std::atomic<bool> stop{false};
    installSweepSignalHandler(stop);
    raise(SIGINT);
    if (!stop.load()) _exit(10);  // the first one must only set the flag
    raise(SIGTERM);
    _exit(11);  // not reached: the second one exits with 130
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
}

}  // namespace
}  // namespace apm::app
