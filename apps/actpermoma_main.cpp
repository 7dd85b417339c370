// actpermoma: the project's command-line entry point (a thin main over apm_app).
#include <cstdint>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "apm/app/command_line.hpp"
#include "apm/app/data_paths.hpp"
#include "apm/app/episode_command.hpp"
#include "apm/app/mapping_demo.hpp"
#include "apm/io/config_json.hpp"
#include "apm/sim/scene.hpp"

namespace {

constexpr const char* kUsage = R"(usage: actpermoma <command> [options]

commands:
  demo    simulated mapping run: a seeded table scene, head-camera views along an arc around
          the rough target, TSDF + navigation map, exported to the output folder
          --scene simple|complex|complex_hard|complex_occluded scene kind (default complex)
          --seed N                              scene seed (default 1)
          --views N                             number of views, 1..360 (default 6)
          --arc-deg D                           arc span in degrees, 0..360 (default 60)
          --noise                               enable the depth-noise model
          --config FILE                         JSON config (see config.json in an output folder);
                                                flags override it
          --out DIR                             output folder (default out/demo)
  episode one whole episode in the internal simulator: the policy looks around, drives, grasps;
          the grasp is judged by physics (Bullet) against the scene's ground truth
          --policy naive|random|breyer|actpermoma|actpermoma_ig_only|actpermoma_no_weights
                                                (default actpermoma)
          --scene simple|complex|complex_hard|complex_occluded scene kind (default simple)
          --seed N                              scene and episode seed (default 0)
          --preset reference|robot              the episode's setup: the authors' experiment
                                                or what serves a real robot (default reference)
          --views N                             view budget (default: the preset's, 30; 40 in
                                                complex_hard)
          --grasp-rule any|side_only|actpermoma_side_only
                                                which grasps the policies may take (default: the
                                                preset's; side_only in complex_hard)
          --baseline-arms reference|ranked|local_yaw
                                                the baselines' grasp execution: left arm at every
                                                yaw (the base's first), both arms ranked by the
                                                map, or the left arm at the 6 nearest yaws
          --exec-check on|off                   ActPerMoMa's executability check
          --grasp-choice best_reach|best_quality_reachable
                                                ActPerMoMa's executed grasp: the one the map
                                                rates best (the authors'), or the detector's
                                                best-ranked one the map rates reachable
          --table-check on|off                  drop grasps whose open gripper reaches below
                                                the table top (default: the preset's)
          --criterion reference|physical        which success criterion decides (and so
                                                whether a failed grasp is retried); both are
                                                reported (default reference)
          --detector geometric|vgn              the grasp detector: the geometric antipodal one
                                                or the learnt VGN network (default geometric)
          --vgn-weights FILE                    the network's weights (.vgnw, e.g. from
                                                scripts/vgn/convert_weights.py); relative: under
                                                the models folder, else here (default
                                                vgn/actpermoma_vgn.vgnw in the models folder)
          --models DIR                          the models folder (default: found as below)
          --noise                               enable the depth-noise model
          --reachability FILE                   reachability map (default: found as below;
                                                built into the cache if missing, about 4 min)
          --out DIR                             write DIR/episode.json (result + every step)
  help    this text

environment: APM_DATA_DIR=DIR  a folder holding robot/, web/, models/ and
                               reachability_tiago_dual.bin
             APM_CACHE_DIR=DIR where a missing map is built (default ~/.cache/actpermoma)
)";

// The usage, then where the data come from on this machine (or why they cannot be found).
std::string usageWithDataPaths(const apm::app::CommandLine& cl) {
  try {
    apm::app::DataPathFlags flags;
    if (const auto map = apm::app::stringFlag(cl, "reachability")) flags.map_file = *map;
    if (const auto models = apm::app::stringFlag(cl, "models")) flags.models_dir = *models;
    return std::string(kUsage).append("\n").append(
        apm::app::describeDataPaths(apm::app::resolveDataPaths(flags)));
  } catch (const std::exception& e) {
    return std::string(kUsage).append("\ndata: ").append(e.what()).append("\n");
  }
}

int runDemo(const apm::app::CommandLine& cl) {
  using namespace apm;
  app::MappingDemoConfig config;
  if (const auto path = app::stringFlag(cl, "config"))
    config = app::mappingDemoConfigFromJson(io::readJsonFile(*path));
  if (const auto kind = app::stringFlag(cl, "scene")) config.scene.kind = sim::sceneKindFromName(*kind);
  if (const auto seed = app::intFlag(cl, "seed", 0, INT64_MAX)) config.scene.seed = static_cast<std::uint64_t>(*seed);
  if (const auto views = app::intFlag(cl, "views", 1, 360)) config.view_count = static_cast<int>(*views);
  if (const auto arc = app::doubleFlag(cl, "arc-deg", 0.0, 360.0)) config.arc_span_rad = *arc * 3.14159265358979323846 / 180.0;
  if (app::hasSwitch(cl, "noise")) config.noise.enabled = true;
  const std::string out = app::stringFlag(cl, "out").value_or("out/demo");
  std::cerr << app::dataPathsLine(app::resolveDataPaths()) << "\n";
  const auto result = app::runMappingDemo(config, out);
  std::cout << app::formatSummary(result, out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const std::map<std::string, apm::app::CommandOptions> commands = {
        {"demo", {{"scene", "seed", "views", "arc-deg", "config", "out"}, {"noise"}}},
        {"episode",
         {{"policy", "scene", "seed", "preset", "views", "grasp-rule", "baseline-arms", "exec-check",
           "grasp-choice", "table-check", "criterion", "detector", "vgn-weights", "models", "reachability", "out"},
          {"noise"}}},
        {"help", {}}};
    const auto cl = apm::app::parseCommandLine(args, commands);
    if (cl.command.empty() || cl.command == "help" || apm::app::hasSwitch(cl, "help")) {
      std::cout << usageWithDataPaths(cl);
      return cl.command.empty() && !apm::app::hasSwitch(cl, "help") ? 2 : 0;
    }
    if (cl.command == "demo") return runDemo(cl);
    if (cl.command == "episode") return apm::app::runEpisodeCommand(cl, std::cout, std::cerr);
    std::cerr << "actpermoma: unknown command '" << cl.command << "'\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "actpermoma: " << e.what() << "\n";
    return 1;
  }
}
