#include "apm/app/data_paths.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include "apm/robot/reachability_builder.hpp"

namespace apm::app {
namespace fs = std::filesystem;

namespace {

bool isFolder(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_regular_file(p, ec);
}

fs::path envPath(const char* name) {
  const char* value = std::getenv(name);
  return value ? fs::path(value) : fs::path();
}

void requireFolderIfSet(const fs::path& p, const char* variable) {
  if (!p.empty() && !isFolder(p))
    throw std::invalid_argument(std::string(variable) + ": '" + p.string() + "' is not a folder");
}

// <executable's folder>/../share/actpermoma, whether or not it exists.
fs::path shareGuess(const DataPathLayout& layout) {
  if (layout.executable.empty() || layout.share_from_bin.empty()) return {};
  return (layout.executable.parent_path() / layout.share_from_bin).lexically_normal();
}

struct Candidate {
  fs::path path;
  DataSource source;
};

// The first candidate that exists; every one is recorded in `looked` (when given).
DataPath firstFound(const std::vector<Candidate>& candidates, bool (*exists)(const fs::path&),
                    std::vector<fs::path>* looked) {
  DataPath found;
  for (const Candidate& c : candidates) {
    if (c.path.empty()) continue;
    if (looked) looked->push_back(c.path);
    if (!found.found() && exists(c.path)) found = {c.path, c.source};
  }
  return found;
}

DataPath writableCache(const DataPathEnvironment& env, const DataPathLayout& layout, bool dev) {
  if (!env.cache_dir.empty()) return {env.cache_dir, DataSource::Cache};
  // A developer's commands share the map scripts/ build into the source tree's cache/, so the
  // 4-minute build happens once per checkout, not once per way of starting a command.
  if (dev && !layout.source_dir.empty())
    return {layout.source_dir / "cache", DataSource::SourceTree};
  if (env.xdg_cache_home.is_absolute()) return {env.xdg_cache_home / "actpermoma", DataSource::Cache};
  if (!env.home.empty()) return {env.home / ".cache" / "actpermoma", DataSource::Cache};
  return {};
}

std::string describe(const DataPath& p, const char* none) {
  if (!p.found()) return none;
  return p.path.string() + " (" + toString(p.source) + ")";
}

// The map: the flag's file as given, else the first existing of the data folder's, the source
// tree's cache/ (developers), the prefix's and the cache's; none existing, the cache's, to build.
void resolveMap(const fs::path& flag, const fs::path& data_dir_map, const fs::path& source_map,
                const fs::path& prefix_map, DataPaths& paths) {
  const fs::path cache_map =
      paths.cache_dir.found() ? paths.cache_dir.path / kReachabilityMapFileName : fs::path();
  if (!flag.empty()) {
    paths.map_file = {flag, DataSource::Flag};
    paths.map_candidates = {flag};
    return;
  }
  std::vector<fs::path> looked;
  paths.map_file = firstFound({{data_dir_map, DataSource::DataDirEnv},
                               {source_map, DataSource::SourceTree},
                               {prefix_map, DataSource::InstallPrefix},
                               {cache_map, paths.cache_dir.source}},
                              isFile, &looked);
  if (!paths.map_file.found() && !cache_map.empty()) paths.map_file = {cache_map, paths.cache_dir.source};
  // For developers the source tree's cache/ is both a place looked at and the cache.
  for (const fs::path& p : looked)
    if (std::find(paths.map_candidates.begin(), paths.map_candidates.end(), p) == paths.map_candidates.end())
      paths.map_candidates.push_back(p);
}

}  // namespace

int expectedMapBuildMinutes() {
  // The default build's budget: both arms, sampling then IK gap filling.
  const robot::ReachabilityBuildConfig config;
  const double seconds = 2.0 * (config.sampling_budget_s_per_arm + config.ik_fill_budget_s_per_arm);
  return static_cast<int>(std::lround(seconds / 60.0));
}

const char* toString(DataSource source) {
  switch (source) {
    case DataSource::Flag: return "flag";
    case DataSource::DataDirEnv: return "APM_DATA_DIR";
    case DataSource::InstallPrefix: return "install prefix";
    case DataSource::SourceTree: return "source tree";
    case DataSource::BuildTree: return "build tree";
    case DataSource::Cache: return "cache";
    case DataSource::None: break;
  }
  return "none";
}

DataPathEnvironment DataPathEnvironment::fromProcess() {
  return {envPath("APM_DATA_DIR"), envPath("APM_CACHE_DIR"), envPath("XDG_CACHE_HOME"),
          envPath("HOME")};
}

DataPathLayout DataPathLayout::fromProcess() {
  DataPathLayout layout;
  std::error_code ec;
  layout.executable = fs::read_symlink("/proc/self/exe", ec);
  layout.share_from_bin = APM_SHARE_FROM_BIN;
  layout.source_dir = APM_SOURCE_TREE_DIR;
  layout.build_dir = APM_BUILD_TREE_DIR;
  layout.source_robot_dir = APM_ROBOT_DATA_DIR;
  layout.source_models_dir = APM_MODELS_DIR;
  return layout;
}

bool DataPathLayout::inBuildTree() const {
  if (executable.empty() || build_dir.empty()) return false;
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(executable, ec);
  const fs::path build = fs::weakly_canonical(build_dir, ec);
  if (ec) return false;
  const auto [b, e] = std::mismatch(build.begin(), build.end(), exe.begin(), exe.end());
  return b == build.end();
}

DataPaths resolveDataPaths(const DataPathFlags& flags, const DataPathEnvironment& env,
                           const DataPathLayout& layout) {
  requireFolderIfSet(env.data_dir, "APM_DATA_DIR");
  requireFolderIfSet(env.cache_dir, "APM_CACHE_DIR");
  // An installed tree is one with its share folder (even if installed inside the build tree);
  // otherwise an executable in the build tree is a developer's, and falls back to the source
  // tree. The prefix's folders are listed among the places looked at even when missing, so a
  // broken install says where its data should be.
  const fs::path guess = shareGuess(layout);
  const bool dev = !isFolder(guess) && layout.inBuildTree();
  const fs::path share = dev ? fs::path() : guess;
  const auto under = [](const fs::path& dir, const char* name) {
    return dir.empty() ? fs::path() : dir / name;
  };
  DataPaths paths;
  paths.cache_dir = writableCache(env, layout, dev);

  paths.robot_dir = firstFound({{under(env.data_dir, "robot"), DataSource::DataDirEnv},
                                {under(share, "robot"), DataSource::InstallPrefix},
                                {dev ? layout.source_robot_dir : fs::path(), DataSource::SourceTree}},
                               [](const fs::path& d) { return isFile(d / kUrdfFileName); },
                               &paths.robot_candidates);

  // An explicit --web is used as given: the server reports a missing folder itself.
  paths.web_dir = !flags.web_dir.empty()
                      ? DataPath{flags.web_dir, DataSource::Flag}
                      : firstFound({{under(env.data_dir, "web"), DataSource::DataDirEnv},
                                    {under(share, "web"), DataSource::InstallPrefix},
                                    {dev ? under(layout.build_dir, "web") : fs::path(), DataSource::BuildTree}},
                                   isFolder, nullptr);

  // An explicit --models is used as given: a weights file under it is reported missing by name.
  paths.models_dir = !flags.models_dir.empty()
                         ? DataPath{flags.models_dir, DataSource::Flag}
                         : firstFound({{under(env.data_dir, "models"), DataSource::DataDirEnv},
                                       {under(share, "models"), DataSource::InstallPrefix},
                                       {dev ? layout.source_models_dir : fs::path(), DataSource::SourceTree}},
                                      isFolder, nullptr);

  resolveMap(flags.map_file, under(env.data_dir, kReachabilityMapFileName),
             dev ? layout.source_dir / "cache" / kReachabilityMapFileName : fs::path(),
             under(share, kReachabilityMapFileName), paths);
  paths.map_exists = isFile(paths.map_file.path);
  if (!layout.executable.empty())
    paths.map_builder = layout.executable.parent_path() / "apm_reachability_build";
  return paths;
}

DataPaths resolveDataPaths(const DataPathFlags& flags) {
  return resolveDataPaths(flags, DataPathEnvironment::fromProcess(), DataPathLayout::fromProcess());
}

std::string dataPathsLine(const DataPaths& paths) {
  std::string line = "data: robot ";
  line.append(describe(paths.robot_dir, "not found"))
      .append(", map ")
      .append(describe(paths.map_file, "none"))
      .append(paths.map_file.found() && !paths.map_exists ? " [missing]" : "")
      .append(", web ")
      .append(describe(paths.web_dir, "built-in index"))
      .append(", models ")
      .append(describe(paths.models_dir, "none"))
      .append(", cache ")
      .append(describe(paths.cache_dir, "none"));
  return line;
}

std::string describeDataPaths(const DataPaths& paths) {
  std::string text =
      "data (each the first found: flag,\n"
      "      $APM_DATA_DIR/{robot,web,models,reachability_tiago_dual.bin},\n"
      "      <executable>/../share/actpermoma, the source tree when run from the build tree):\n";
  text.append("  robot description  ").append(describe(paths.robot_dir, "not found")).append("\n");
  text.append("  reachability map   ").append(describe(paths.map_file, "none"));
  if (paths.map_file.found() && !paths.map_exists)
    text.append(" [missing: built there on first use, about ")
        .append(std::to_string(expectedMapBuildMinutes()))
        .append(" min]");
  text.append("\n  web files          ").append(describe(paths.web_dir, "built-in index page"));
  text.append("\n  models             ").append(describe(paths.models_dir, "none"));
  text.append("\n  writable cache     ").append(describe(paths.cache_dir, "none"));
  text.append(
      "\n                     ($APM_CACHE_DIR, else the source tree's cache/ from the build tree,\n"
      "                     else $XDG_CACHE_HOME/actpermoma, else ~/.cache/actpermoma)\n");
  return text;
}

std::string missingMapMessage(const DataPaths& paths, const std::string& reason,
                              const std::string& map_flag) {
  std::string text = "reachability map: ";
  text.append(reason).append("\n  looked at:");
  for (const fs::path& p : paths.map_candidates) text.append("\n    ").append(p.string());
  if (paths.map_candidates.empty()) text.append(" nowhere (no flag, APM_DATA_DIR, prefix or cache)");
  const fs::path target = paths.map_file.found() ? paths.map_file.path
                                                 : fs::path("DIR") / kReachabilityMapFileName;
  const fs::path builder = paths.map_builder.empty() ? fs::path("apm_reachability_build") : paths.map_builder;
  text.append("\n  build it once (about ")
      .append(std::to_string(expectedMapBuildMinutes()))
      .append(" min on 2 cores): ")
      .append(builder.string())
      .append(" --out ")
      .append(target.string());
  text.append("\n  or point at an existing map: ");
  if (!map_flag.empty()) text.append(map_flag).append(", or ");
  text.append("APM_DATA_DIR=DIR with DIR/").append(kReachabilityMapFileName);
  return text;
}

}  // namespace apm::app
