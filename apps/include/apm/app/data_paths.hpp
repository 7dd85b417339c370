#pragma once
// Where every command finds its data, wherever it is started: the robot description (URDF), the
// reachability map, the web files, the models (the learnt grasp detector's weights) and a
// writable cache. Each is the first found of
//   1. the command's flag, where it has one (--reachability FILE, --web DIR, --models DIR);
//   2. $APM_DATA_DIR, a folder holding any of robot/, web/, models/ and
//      reachability_tiago_dual.bin (the same layout as an installed share/actpermoma);
//   3. the install prefix: <executable's folder>/../share/actpermoma (found via /proc/self/exe);
//   4. the source tree, only for an executable in the build tree that is not an installed one
//      (developers): robot/data, web/, models/ and cache/ (where scripts/ build the map), the
//      last looked at before the prefix so the scripts' map is found first;
//   5. for the map, the writable cache, last.
// The map is generated data, never installed: when none is found it is built on first use into
// the writable cache, which is $APM_CACHE_DIR, else the source tree's cache/ for a developer's
// executable, else $XDG_CACHE_HOME/actpermoma, else ~/.cache/actpermoma.
#include <filesystem>
#include <string>
#include <vector>

namespace apm::app {

inline constexpr const char* kReachabilityMapFileName = "reachability_tiago_dual.bin";
inline constexpr const char* kUrdfFileName = "tiago_dual.urdf";

// Why a path was chosen, for the line every command prints at start.
enum class DataSource { None, Flag, DataDirEnv, InstallPrefix, SourceTree, BuildTree, Cache };
[[nodiscard]] const char* toString(DataSource source);

struct DataPath {
  std::filesystem::path path;  // empty: none found
  DataSource source = DataSource::None;
  [[nodiscard]] bool found() const { return !path.empty(); }
};

struct DataPaths {
  DataPath robot_dir;  // holds tiago_dual.urdf
  DataPath map_file;   // the reachability map; when missing, where it will be built (or empty)
  bool map_exists = false;
  DataPath web_dir;    // empty: the server's built-in index page
  DataPath models_dir; // holds vgn/ (the learnt detector's weights); empty: none found
  DataPath cache_dir;  // writable cache folder (created on first write); empty: none
  std::vector<std::filesystem::path> robot_candidates;  // every place looked at, in order
  std::vector<std::filesystem::path> map_candidates;
  std::filesystem::path map_builder;  // apm_reachability_build next to this executable

  [[nodiscard]] std::filesystem::path urdfFile() const { return robot_dir.path / kUrdfFileName; }
};

// Explicit choices from a command line; empty = not given.
struct DataPathFlags {
  std::filesystem::path map_file;
  std::filesystem::path web_dir;
  std::filesystem::path models_dir;
};

// The environment variables the resolver honours; empty = unset.
struct DataPathEnvironment {
  std::filesystem::path data_dir;        // APM_DATA_DIR
  std::filesystem::path cache_dir;       // APM_CACHE_DIR
  std::filesystem::path xdg_cache_home;  // XDG_CACHE_HOME (ignored unless absolute)
  std::filesystem::path home;            // HOME
  static DataPathEnvironment fromProcess();
};

// Where this executable and the trees it was built from are.
struct DataPathLayout {
  std::filesystem::path executable;           // absolute
  std::filesystem::path share_from_bin;       // install: bin/ -> share/actpermoma, relative
  std::filesystem::path source_dir;           // the source tree (compiled in)
  std::filesystem::path build_dir;            // the build tree (compiled in)
  std::filesystem::path source_robot_dir;     // robot/data in the source tree
  std::filesystem::path source_models_dir;    // models/ in the source tree
  static DataPathLayout fromProcess();        // /proc/self/exe and the compiled-in paths
  [[nodiscard]] bool inBuildTree() const;
};

// Throws std::invalid_argument naming the variable when APM_DATA_DIR or APM_CACHE_DIR is set
// but is not a folder (a typo must not silently fall back to other data).
[[nodiscard]] DataPaths resolveDataPaths(const DataPathFlags& flags, const DataPathEnvironment& env,
                                         const DataPathLayout& layout);
[[nodiscard]] DataPaths resolveDataPaths(const DataPathFlags& flags = {});

// "data: robot DIR (install prefix), map FILE (APM_DATA_DIR), web built-in, models DIR (source
// tree), cache DIR (cache)".
[[nodiscard]] std::string dataPathsLine(const DataPaths& paths);
// The --help section: the search order and what it resolves to here.
[[nodiscard]] std::string describeDataPaths(const DataPaths& paths);

// How long the default map build takes on the target machine (its time budget), in minutes.
[[nodiscard]] int expectedMapBuildMinutes();

// Why the map is not usable (`reason`), every place looked at, the exact command that builds it
// once, and how to point at an existing one (`map_flag`, e.g. "--reachability FILE"; empty when
// the command has no such flag).
[[nodiscard]] std::string missingMapMessage(const DataPaths& paths, const std::string& reason,
                                            const std::string& map_flag);

}  // namespace apm::app
