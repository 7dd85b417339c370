#include "apm/app/episode_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <stdexcept>

#include "apm/app/robot_data.hpp"
#include "apm/experiments/episode_json.hpp"
#include "apm/io/config_json.hpp"
#include "apm/io/snapshot_json.hpp"
#include "apm/sim/scene_generator.hpp"

namespace apm::app {
namespace {

// A named value read through fromString, the flag named in its error.
template <class T>
std::optional<T> namedFlag(const CommandLine& cl, const std::string& flag,
                           T (*fromString)(const std::string&)) {
  const auto value = stringFlag(cl, flag);
  if (!value) return std::nullopt;
  try {
    return fromString(*value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--" + flag + ": " + e.what());
  }
}

bool onOff(const std::string& value) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw std::invalid_argument("'" + value + "' (expected on or off)");
}

// --preset and the setup's overrides (episode_setup.hpp).
void readSetupFlags(const CommandLine& cl, experiments::EpisodeSpec& spec) {
  if (const auto p = namedFlag(cl, "preset", experiments::presetFromString)) spec.preset = *p;
  experiments::PolicyOverrides& o = spec.overrides;
  if (const auto views = intFlag(cl, "views", 1, 1000)) o.max_views = static_cast<int>(*views);
  o.grasp_rule = namedFlag(cl, "grasp-rule", experiments::graspRuleFromString);
  o.baseline_arms = namedFlag(cl, "baseline-arms", experiments::baselineArmsFromString);
  o.exec_check = namedFlag(cl, "exec-check", onOff);
  o.grasp_choice = namedFlag(cl, "grasp-choice", experiments::graspChoiceFromString);
  o.table_check = namedFlag(cl, "table-check", onOff);
}

}  // namespace

int runEpisodeCommand(const CommandLine& cl, std::ostream& out, std::ostream& log) {
  experiments::EpisodeSpec spec;
  spec.policy = stringFlag(cl, "policy").value_or("actpermoma");
  if (!experiments::isKnownPolicy(spec.policy))
    throw std::invalid_argument("--policy: unknown policy '" + spec.policy + "'");
  if (const auto kind = stringFlag(cl, "scene")) spec.scene_kind = sim::sceneKindFromName(*kind);
  if (const auto seed = intFlag(cl, "seed", 0, INT64_MAX)) spec.seed = static_cast<std::uint64_t>(*seed);
  if (const auto c = stringFlag(cl, "criterion"))
    spec.criterion = experiments::successCriterionFromString(*c);
  if (const auto d = stringFlag(cl, "detector")) {
    try {
      spec.detector = experiments::graspDetectorFromString(*d);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--detector: ") + e.what());
    }
  }
  readSetupFlags(cl, spec);
  experiments::EpisodeConfigOverrides overrides;
  if (const auto weights = stringFlag(cl, "vgn-weights")) {
    if (spec.detector != experiments::GraspDetectorKind::Vgn)
      throw std::invalid_argument("--vgn-weights needs --detector vgn");
    overrides.policy["vgn_detector"]["weights"] = *weights;
  }
  experiments::EpisodeRunnerConfig config;
  config.depth_noise.enabled = hasSwitch(cl, "noise");
  DataPathFlags flags;
  if (const auto map = stringFlag(cl, "reachability")) flags.map_file = *map;
  if (const auto models = stringFlag(cl, "models")) flags.models_dir = *models;
  const DataPaths paths = resolveDataPaths(flags);
  log << dataPathsLine(paths) << "\n";
  const auto runner = makeEpisodeRunner(paths, log, "--reachability FILE", config);

  experiments::EpisodeLog episode_log;
  sim::SceneGenConfig scene = runner->config().scene;  // as run() makes it
  scene.kind = spec.scene_kind;
  scene.seed = spec.seed;
  const auto session = runner->open(sim::generateScene(scene), spec, std::nullopt, overrides);
  session->runToEnd(&episode_log);
  const experiments::EpisodeResult result = session->result();

  for (const auto& s : episode_log.steps) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "step %2d  base (%6.2f, %6.2f, %5.2f)  %-7s  paths %2zu  grasps %2zu  %-5s  %5.1f ms\n",
                  s.step_index, s.base_W.x_m, s.base_W.y_m, s.base_W.yaw_rad,
                  s.mode == core::GoalMode::Explore ? "explore" : "grasp", s.paths.size(),
                  s.grasps.size(), core::toString(s.decision.kind), s.timings.total_ms);
    out << line;
  }
  for (const auto& a : result.attempts)
    out << "grasp at step " << a.step << " (quality " << a.quality << "): reference "
        << experiments::toString(a.reference) << ", physical " << experiments::toString(a.physical)
        << "\n  reference: " << a.reference_detail << "\n  physical: " << a.physical_detail << "\n";
  out << "outcome (" << experiments::toString(spec.criterion) << " criterion, "
      << experiments::toString(spec.detector) << " detector) "
      << experiments::toString(result.outcome) << ": " << result.detail << "\n"
      << std::fixed << std::setprecision(2) << "views " << result.views << ", base distance "
      << result.base_distance_m << " m, planning " << result.plan_ms_mean << " ms/step (max "
      << result.plan_ms_max << "), episode " << result.wall_s << " s\n";
  if (const auto dir = stringFlag(cl, "out")) {
    std::filesystem::create_directories(*dir);
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& s : episode_log.steps) steps.push_back(io::toJson(s));
    const std::string path = (std::filesystem::path(*dir) / "episode.json").string();
    io::writeJsonFile(path, {{"result", experiments::toJson(result)}, {"steps", std::move(steps)}});
    out << "log written to " << path << "\n";
  }
  return 0;
}

}  // namespace apm::app
