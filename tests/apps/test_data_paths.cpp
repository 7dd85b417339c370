#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "apm/app/data_paths.hpp"
#include "apm/app/robot_data.hpp"

namespace apm::app {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& file, const std::string& text = "x") {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// Sets (or unsets) one environment variable and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) setenv(name, value->c_str(), 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) setenv(name_, old_->c_str(), 1);
    else unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A fake machine in a per-process temporary folder: an installed tree, a source tree with its
// build tree, a data folder and a home.
class DataPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "apm_data_paths_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
    prefix_ = root_ / "prefix";
    source_ = root_ / "src";
    data_ = root_ / "data";
    home_ = root_ / "home";
    fs::create_directories(prefix_ / "bin");
    fs::create_directories(home_);
    touch(source_ / "robot" / "data" / kUrdfFileName);
    fs::create_directories(source_ / "build" / "apps");
    installed_.executable = prefix_ / "bin" / "actpermoma";
    installed_.share_from_bin = "../share/actpermoma";
    installed_.source_dir = source_;
    installed_.build_dir = source_ / "build";
    installed_.source_robot_dir = source_ / "robot" / "data";
    installed_.source_models_dir = source_ / "models";
    developer_ = installed_;
    developer_.executable = source_ / "build" / "apps" / "actpermoma";
    env_.home = home_;
  }
  void TearDown() override { fs::remove_all(root_); }

  void install() { touch(prefix_ / "share" / "actpermoma" / "robot" / kUrdfFileName); }

  fs::path root_, prefix_, source_, data_, home_;
  DataPathLayout installed_, developer_;
  DataPathEnvironment env_;
};

TEST_F(DataPathsTest, InstalledTreeUsesItsShareFolderAndTheUserCache) {
  install();
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  EXPECT_EQ(p.robot_dir.path, prefix_ / "share" / "actpermoma" / "robot");
  EXPECT_EQ(p.robot_dir.source, DataSource::InstallPrefix);
  EXPECT_EQ(p.cache_dir.path, home_ / ".cache" / "actpermoma");
  EXPECT_EQ(p.map_file.path, home_ / ".cache" / "actpermoma" / kReachabilityMapFileName);
  EXPECT_FALSE(p.map_exists);
  EXPECT_FALSE(p.web_dir.found());
  EXPECT_EQ(p.map_builder, prefix_ / "bin" / "apm_reachability_build");
}

TEST_F(DataPathsTest, InstalledTreeNeverFallsBackToTheSourceTree) {
  touch(source_ / "cache" / kReachabilityMapFileName);
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  EXPECT_FALSE(p.robot_dir.found());
  EXPECT_FALSE(p.map_exists);
  for (const fs::path& looked : p.map_candidates) EXPECT_NE(looked, source_ / "cache" / kReachabilityMapFileName);
}

TEST_F(DataPathsTest, DataDirBeatsThePrefixAndFlagsBeatTheDataDir) {
  install();
  touch(data_ / "robot" / kUrdfFileName);
  touch(data_ / kReachabilityMapFileName);
  fs::create_directories(data_ / "web");
  env_.data_dir = data_;
  DataPaths p = resolveDataPaths({}, env_, installed_);
  EXPECT_EQ(p.robot_dir.path, data_ / "robot");
  EXPECT_EQ(p.robot_dir.source, DataSource::DataDirEnv);
  EXPECT_EQ(p.map_file.path, data_ / kReachabilityMapFileName);
  EXPECT_EQ(p.map_file.source, DataSource::DataDirEnv);
  EXPECT_TRUE(p.map_exists);
  EXPECT_EQ(p.web_dir.path, data_ / "web");

  const DataPathFlags flags{root_ / "my.bin", root_ / "ui", {}};
  p = resolveDataPaths(flags, env_, installed_);
  EXPECT_EQ(p.map_file.path, root_ / "my.bin");
  EXPECT_EQ(p.map_file.source, DataSource::Flag);
  EXPECT_FALSE(p.map_exists);  // a flagged file is used (or built) there, not searched past
  EXPECT_EQ(p.map_candidates, std::vector<fs::path>{root_ / "my.bin"});
  EXPECT_EQ(p.web_dir.path, root_ / "ui");
  EXPECT_EQ(p.web_dir.source, DataSource::Flag);
}

TEST_F(DataPathsTest, ADataDirWithOnlyTheMapTakesTheRestFromThePrefix) {
  install();
  touch(data_ / kReachabilityMapFileName);
  env_.data_dir = data_;
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  EXPECT_EQ(p.robot_dir.source, DataSource::InstallPrefix);
  EXPECT_EQ(p.map_file.source, DataSource::DataDirEnv);
  EXPECT_EQ(p.robot_candidates.front(), data_ / "robot");
}

TEST_F(DataPathsTest, BuildTreeExecutablesUseTheSourceTreeAndItsCache) {
  const DataPaths missing = resolveDataPaths({}, env_, developer_);
  EXPECT_EQ(missing.robot_dir.path, source_ / "robot" / "data");
  EXPECT_EQ(missing.robot_dir.source, DataSource::SourceTree);
  EXPECT_EQ(missing.cache_dir.path, source_ / "cache");  // where scripts/ build the map
  EXPECT_EQ(missing.map_file.path, source_ / "cache" / kReachabilityMapFileName);
  EXPECT_FALSE(missing.map_exists);

  touch(source_ / "cache" / kReachabilityMapFileName);
  env_.cache_dir = root_;  // an explicit cache does not hide the source tree's map
  const DataPaths found = resolveDataPaths({}, env_, developer_);
  EXPECT_TRUE(found.map_exists);
  EXPECT_EQ(found.map_file.path, source_ / "cache" / kReachabilityMapFileName);
  EXPECT_EQ(found.cache_dir.path, root_);
}

TEST_F(DataPathsTest, ATreeInstalledInsideTheBuildTreeIsAnInstalledTree) {
  DataPathLayout inside = developer_;
  const fs::path prefix = source_ / "build" / "staging";
  inside.executable = prefix / "bin" / "actpermoma";
  touch(prefix / "share" / "actpermoma" / "robot" / kUrdfFileName);
  const DataPaths p = resolveDataPaths({}, env_, inside);
  EXPECT_EQ(p.robot_dir.path, prefix / "share" / "actpermoma" / "robot");
  EXPECT_EQ(p.cache_dir.path, home_ / ".cache" / "actpermoma");
}

TEST_F(DataPathsTest, CacheIsApmCacheDirThenXdgThenHome) {
  install();
  env_.xdg_cache_home = root_ / "xdg";
  EXPECT_EQ(resolveDataPaths({}, env_, installed_).cache_dir.path, root_ / "xdg" / "actpermoma");
  env_.cache_dir = root_;
  EXPECT_EQ(resolveDataPaths({}, env_, installed_).cache_dir.path, root_);
  env_.cache_dir.clear();
  env_.xdg_cache_home = "relative/xdg";  // the XDG spec says to ignore a relative path
  EXPECT_EQ(resolveDataPaths({}, env_, installed_).cache_dir.path, home_ / ".cache" / "actpermoma");
  env_.xdg_cache_home.clear();
  env_.home.clear();
  const DataPaths none = resolveDataPaths({}, env_, installed_);
  EXPECT_FALSE(none.cache_dir.found());
  EXPECT_FALSE(none.map_file.found());
}

TEST_F(DataPathsTest, VariablesThatAreNotFoldersAreErrorsNamingThem) {
  touch(root_ / "a_file");
  env_.data_dir = root_ / "a_file";
  try {
    (void)resolveDataPaths({}, env_, installed_);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("APM_DATA_DIR"), std::string::npos) << e.what();
  }
  env_.data_dir.clear();
  env_.cache_dir = root_ / "missing";
  EXPECT_THROW((void)resolveDataPaths({}, env_, installed_), std::invalid_argument);
}

TEST_F(DataPathsTest, ProcessEnvironmentIsHonouredAndDefaultsToTheSourceTree) {
  // This test binary lives in the build tree, so without APM_DATA_DIR the robot comes from the
  // source tree, as for every developer's command.
  {
    ScopedEnv unset("APM_DATA_DIR", std::nullopt);
    const DataPaths p = resolveDataPaths();
    EXPECT_EQ(p.robot_dir.source, DataSource::SourceTree);
    EXPECT_TRUE(fs::is_regular_file(p.urdfFile())) << p.urdfFile();
  }
  touch(data_ / "robot" / kUrdfFileName);
  {
    ScopedEnv set("APM_DATA_DIR", data_.string());
    ScopedEnv cache("APM_CACHE_DIR", root_.string());
    const DataPaths p = resolveDataPaths();
    EXPECT_EQ(p.robot_dir.path, data_ / "robot");
    EXPECT_EQ(p.cache_dir.path, root_);
  }
}

TEST_F(DataPathsTest, MissingMapMessageNamesEveryPlaceAndTheBuildCommand) {
  install();
  env_.data_dir = data_;
  fs::create_directories(data_);
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  const std::string text = missingMapMessage(p, "not found", "--reachability FILE");
  const fs::path target = home_ / ".cache" / "actpermoma" / kReachabilityMapFileName;
  EXPECT_NE(text.find((data_ / kReachabilityMapFileName).string()), std::string::npos) << text;
  EXPECT_NE(text.find((prefix_ / "share" / "actpermoma" / kReachabilityMapFileName).string()),
            std::string::npos) << text;
  const std::string build = (prefix_ / "bin" / "apm_reachability_build").string() + " --out " + target.string();
  EXPECT_NE(text.find(build), std::string::npos) << text;
  EXPECT_NE(text.find("--reachability FILE"), std::string::npos) << text;
  EXPECT_NE(text.find("APM_DATA_DIR=DIR"), std::string::npos) << text;
  EXPECT_NE(text.find("min"), std::string::npos) << text;
}

TEST_F(DataPathsTest, LineAndHelpStateEveryPath) {
  install();
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  const std::string line = dataPathsLine(p);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_NE(line.find((prefix_ / "share" / "actpermoma" / "robot").string() + " (install prefix)"),
            std::string::npos) << line;
  EXPECT_NE(line.find("[missing]"), std::string::npos) << line;
  EXPECT_NE(line.find("web built-in index"), std::string::npos) << line;
  const std::string help = describeDataPaths(p);
  EXPECT_NE(help.find(p.map_file.path.string()), std::string::npos) << help;
  EXPECT_NE(help.find("APM_CACHE_DIR"), std::string::npos) << help;
}

// The learnt detector's weights folder: flag, APM_DATA_DIR/models, the prefix's, the source tree's
// (developers only); printed with the others.
TEST_F(DataPathsTest, TheModelsFolderIsFoundLikeTheRobotData) {
  fs::create_directories(source_ / "models" / "vgn");
  EXPECT_EQ(resolveDataPaths({}, env_, developer_).models_dir.path, source_ / "models");
  EXPECT_EQ(resolveDataPaths({}, env_, developer_).models_dir.source, DataSource::SourceTree);
  EXPECT_FALSE(resolveDataPaths({}, env_, installed_).models_dir.found());

  install();
  fs::create_directories(prefix_ / "share" / "actpermoma" / "models");
  DataPaths p = resolveDataPaths({}, env_, installed_);
  EXPECT_EQ(p.models_dir.path, prefix_ / "share" / "actpermoma" / "models");
  EXPECT_EQ(p.models_dir.source, DataSource::InstallPrefix);

  fs::create_directories(data_ / "models");
  env_.data_dir = data_;
  p = resolveDataPaths({}, env_, installed_);
  EXPECT_EQ(p.models_dir.path, data_ / "models");
  EXPECT_EQ(p.models_dir.source, DataSource::DataDirEnv);
  EXPECT_NE(dataPathsLine(p).find("models " + (data_ / "models").string() + " (APM_DATA_DIR)"),
            std::string::npos)
      << dataPathsLine(p);
  EXPECT_NE(describeDataPaths(p).find((data_ / "models").string()), std::string::npos);

  DataPathFlags flags;
  flags.models_dir = root_ / "mine";  // used as given, existing or not
  p = resolveDataPaths(flags, env_, installed_);
  EXPECT_EQ(p.models_dir.path, root_ / "mine");
  EXPECT_EQ(p.models_dir.source, DataSource::Flag);
}

TEST_F(DataPathsTest, MissingRobotDescriptionListsWhereItLooked) {
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  try {
    (void)loadRobotModel(p);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((prefix_ / "share" / "actpermoma" / "robot").string()),
              std::string::npos) << e.what();
  }
}

// The real robot model, from this build's source tree.
std::shared_ptr<const robot::TiagoModel> realModel() {
  static const auto model = loadRobotModel(resolveDataPaths());
  return model;
}

TEST_F(DataPathsTest, UnwritableCacheFailsAtOnceInsteadOfBuildingForMinutes) {
  install();
  touch(root_ / "not_a_folder");
  env_.home = root_ / "not_a_folder";  // so ~/.cache/actpermoma cannot be created
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  ASSERT_FALSE(p.map_exists);
  std::ostringstream log;
  try {
    (void)loadReachabilityMap(p, *realModel(), log, "--reachability FILE");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot create"), std::string::npos) << what;
    EXPECT_NE(what.find("apm_reachability_build --out " + p.map_file.path.string()), std::string::npos)
        << what;
  }
  EXPECT_EQ(log.str().find("building"), std::string::npos) << log.str();
}

TEST_F(DataPathsTest, UnusableMapInADataFolderIsReportedNotRebuilt) {
  install();
  touch(data_ / kReachabilityMapFileName, "not a map");
  env_.data_dir = data_;
  const DataPaths p = resolveDataPaths({}, env_, installed_);
  ASSERT_TRUE(p.map_exists);
  std::ostringstream log;
  try {
    (void)loadReachabilityMap(p, *realModel(), log, "");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((data_ / kReachabilityMapFileName).string() + " is unusable"), std::string::npos)
        << what;
  }
  EXPECT_TRUE(log.str().empty()) << log.str();
}

TEST(DataPathsWeb, ADeveloperServesTheBrowserUiBuiltIntoTheBuildTree) {
  const fs::path root = fs::temp_directory_path() / ("apm_web_paths_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "src" / "web");  // the sources: not what the server serves
  fs::create_directories(root / "src" / "build" / "apps");
  DataPathLayout developer;
  developer.executable = root / "src" / "build" / "apps" / "actpermoma-server";
  developer.source_dir = root / "src";
  developer.build_dir = root / "src" / "build";
  DataPathEnvironment env;
  env.home = root / "home";
  EXPECT_FALSE(resolveDataPaths({}, env, developer).web_dir.found());  // not built yet

  fs::create_directories(root / "src" / "build" / "web");
  const DataPaths p = resolveDataPaths({}, env, developer);
  EXPECT_EQ(p.web_dir.path, root / "src" / "build" / "web");
  EXPECT_EQ(p.web_dir.source, DataSource::BuildTree);
  fs::remove_all(root);
}

}  // namespace
}  // namespace apm::app
