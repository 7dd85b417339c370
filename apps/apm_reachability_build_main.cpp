// apm_reachability_build: builds the TIAGo++ reachability map (both arms) into its cache file,
// or checks an existing one against IK. A thin main over robot/'s builder and cache.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "apm/app/command_line.hpp"
#include "apm/app/data_paths.hpp"
#include "apm/app/robot_data.hpp"
#include "apm/robot/reachability_builder.hpp"
#include "apm/robot/reachability_cache.hpp"
#include "apm/robot/reachability_io.hpp"
#include "apm/robot/reachability_quality.hpp"

namespace {

constexpr const char* kUsage = R"(usage: apm_reachability_build [options]
  --out PATH          map file (default: the map the commands find, else the one they
                      would build: see "data" below)
  --if-missing        keep a valid existing file; build only if it is missing or invalid
  --check-only PATH   load an existing map and only compare it with IK
  --check POSES       after building, compare with IK on POSES random poses per arm
  --seed N            sampling seed (default 1)
  --threads N         sampling threads, 1..64 (default 2)
  --sampling-s S      sampling budget per arm in seconds (default 90)
  --ik-fill-s S       IK gap-filling budget per arm in seconds (default 30; 0 = off)
  --samples N         sample cap per arm (a sample-limited build is reproducible)
  --urdf PATH         robot description (default: tiago_dual.urdf in the robot folder below)
environment: APM_DATA_DIR, APM_CACHE_DIR (see actpermoma --help)
)";

using namespace apm;

void printQuality(const robot::TiagoModel& model, const robot::ReachabilityMap& map,
                  int poses, std::uint64_t seed) {
  core::Rng rng(seed + 1000);
  robot::ReachabilityQualityConfig qc;
  qc.poses = poses;
  for (robot::Arm arm : robot::kArms) {
    const auto q = robot::checkReachabilityAgainstIk(model, map, arm, rng, qc);
    std::printf("%s arm vs IK (%d poses): high-score cells IK-solvable %d/%d (%.1f%%), "
                "zero cells IK-unsolvable %d/%d (%.1f%%), low-score cells solvable %d/%d\n",
                robot::armName(arm), poses, q.high_ik_ok, q.high, 100.0 * q.highSolvableRate(),
                q.zero_ik_fail, q.zero, 100.0 * q.zeroUnsolvableRate(), q.low_ik_ok, q.low);
  }
}

void printInfo(const robot::ReachabilityMap& map) {
  const auto& info = map.info();
  std::printf("map: built in %.1f s from %llu + %llu samples, %llu cells filled by IK, "
              "cells left %zu right %zu, %.1f MB\n",
              info.build_seconds, static_cast<unsigned long long>(info.samples_per_arm[0]),
              static_cast<unsigned long long>(info.samples_per_arm[1]),
              static_cast<unsigned long long>(info.ik_filled_cells),
              map.arm(robot::Arm::Left).cellCount(), map.arm(robot::Arm::Right).cellCount(),
              static_cast<double>(map.memoryBytes()) / 1e6);
}

// The robot model from --urdf, else from where the other commands find it.
std::shared_ptr<const robot::TiagoModel> loadModel(const app::CommandLine& cl,
                                                   const app::DataPaths& paths) {
  const auto urdf = app::stringFlag(cl, "urdf");
  if (!urdf) return app::loadRobotModel(paths);
  robot::TiagoModelConfig model_config;
  model_config.urdf_path = *urdf;
  auto model = robot::TiagoModel::load(model_config);
  if (!model.ok()) throw std::runtime_error(model.error);
  return model.model;
}

int run(const app::CommandLine& cl) {
  robot::ReachabilityBuildConfig config;
  app::DataPathFlags flags;
  if (const auto v = app::stringFlag(cl, "out")) flags.map_file = *v;
  const app::DataPaths paths = app::resolveDataPaths(flags);
  std::fprintf(stderr, "%s\n", app::dataPathsLine(paths).c_str());
  if (const auto v = app::intFlag(cl, "seed", 0, INT64_MAX)) config.seed = static_cast<std::uint64_t>(*v);
  if (const auto v = app::intFlag(cl, "threads", 1, 64)) config.threads = static_cast<int>(*v);
  if (const auto v = app::doubleFlag(cl, "sampling-s", 0.1, 86400.0)) config.sampling_budget_s_per_arm = *v;
  if (const auto v = app::doubleFlag(cl, "ik-fill-s", 0.0, 86400.0)) config.ik_fill_budget_s_per_arm = *v;
  if (const auto v = app::intFlag(cl, "samples", 1, INT64_MAX)) config.max_samples_per_arm = static_cast<std::uint64_t>(*v);
  const int check_poses = static_cast<int>(app::intFlag(cl, "check", 0, 10'000'000).value_or(0));
  const auto model = loadModel(cl, paths);

  if (const auto path = app::stringFlag(cl, "check-only")) {
    const auto loaded = robot::loadReachabilityMap(*path);
    if (!loaded.ok()) throw std::runtime_error(loaded.error);
    printInfo(loaded.map);
    printQuality(*model, loaded.map, check_poses > 0 ? check_poses : 2000, config.seed);
    return 0;
  }
  if (!paths.map_file.found())
    throw std::runtime_error("no writable cache folder for the map: give --out PATH or set APM_CACHE_DIR");
  const std::string out = paths.map_file.path.string();
  const auto progress = [](robot::Arm arm, const char* phase, double f) {
    std::fprintf(stderr, "  %s arm %s %.0f%%\n", robot::armName(arm), phase, 100.0 * f);
  };
  if (const auto dir = std::filesystem::path(out).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  robot::ReachabilityMap map;
  if (app::hasSwitch(cl, "if-missing")) {
    auto cached = robot::loadOrBuildReachabilityMap(out, *model, config, progress);
    if (!cached.ok()) throw std::runtime_error(cached.error);
    if (cached.rebuilt) std::printf("rebuilt %s (%s)\n", out.c_str(), cached.rebuild_reason.c_str());
    else std::printf("%s is present and valid\n", out.c_str());
    map = std::move(cached.map);
  } else {
    auto built = robot::buildReachabilityMap(*model, config, progress);
    if (!built.ok()) throw std::runtime_error(built.error);
    if (const std::string err = robot::saveReachabilityMap(built.map, out); !err.empty())
      throw std::runtime_error(err);
    std::printf("wrote %s\n", out.c_str());
    map = std::move(built.map);
  }
  printInfo(map);
  if (check_poses > 0) printQuality(*model, map, check_poses, config.seed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const auto cl = app::parseCommandLine(
        args,
        {"out", "check-only", "check", "seed", "threads", "sampling-s", "ik-fill-s", "samples", "urdf"},
        {"if-missing", "help"});
    if (app::hasSwitch(cl, "help")) {
      app::DataPathFlags flags;
      if (const auto v = app::stringFlag(cl, "out")) flags.map_file = *v;
      std::printf("%s\n%s", kUsage, app::describeDataPaths(app::resolveDataPaths(flags)).c_str());
      return 0;
    }
    if (!cl.command.empty()) throw std::invalid_argument("unexpected argument '" + cl.command + "'");
    return run(cl);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apm_reachability_build: %s\n", e.what());
    return 1;
  }
}
