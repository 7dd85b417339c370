#include "apm/experiments/vgn_data_cli.hpp"

#include <charconv>
#include <stdexcept>
#include <thread>

namespace apm::experiments {

std::string vgnDataUsage() {
  return "usage: actpermoma-vgn-data --out DIR --scenes N [--grasps-per-scene G] [--seed S]\n"
         "                           [--threads T] [--kind pile|packed|both] [--views vgn|robot]\n"
         "VGN's training data (Breyer et al. 2020) labelled in our simulator: scenes 0..N-1,\n"
         "each a pile or packed arrangement of YCB objects, 1-6 random depth views in a 40^3\n"
         "TSDF, G grasps on the observed surface, each tried at 6 yaws by the Bullet judge.\n"
         "  --out DIR             DIR/scenes/scene_000123.{npz,json}, DIR/manifest.json\n"
         "  --scenes N            scenes 0..N-1; finished ones are skipped (resume, extend)\n"
         "  --grasps-per-scene G  default 120 (VGN)\n"
         "  --seed S              default 0; scene k depends on (S, k) alone\n"
         "  --threads T           scenes in parallel; default: all cores\n"
         "  --kind K              pile, packed or both (even scenes pile); default both\n"
         "  --views V             vgn (default: VGN's cameras) or robot (the TIAGo head camera\n"
         "                        as an episode moves it, 1-30 views; vgn_robot_views.hpp)\n"
         "Protocol, file format and rates: docs/vgn_data.md.\n";
}

namespace {

std::uint64_t unsignedValue(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(option + ": expected a non-negative integer, got '" + text + "'");
  return v;
}

int intValue(const std::string& option, const std::string& text, std::uint64_t lo) {
  const std::uint64_t v = unsignedValue(option, text);
  if (v < lo || v > 1000000)
    throw std::invalid_argument(option + ": expected an integer in [" + std::to_string(lo) +
                                ", 1000000], got '" + text + "'");
  return static_cast<int>(v);
}

VgnViewMode viewModeValue(const std::string& option, const std::string& text) {
  try {
    return vgnViewModeFromName(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

}  // namespace

std::optional<VgnRunConfig> parseVgnDataArgs(const std::vector<std::string>& args) {
  VgnRunConfig c;
  c.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool have_scenes = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") return std::nullopt;
    if (i + 1 >= args.size()) throw std::invalid_argument(a + ": unknown option or missing value");
    const std::string& v = args[++i];
    if (a == "--out") c.out_dir = v;
    else if (a == "--scenes") c.scenes = unsignedValue(a, v), have_scenes = true;
    else if (a == "--grasps-per-scene") c.data.grasps_per_scene = intValue(a, v, 0);
    else if (a == "--seed") c.seed = unsignedValue(a, v);
    else if (a == "--threads") c.threads = intValue(a, v, 1);
    else if (a == "--kind") c.kind = vgnKindChoiceFromName(v);
    else if (a == "--views") {
      if (viewModeValue(a, v) == VgnViewMode::Robot) c.data.useRobotViews();
    }
    else throw std::invalid_argument(a + ": unknown option (see --help)");
  }
  if (c.out_dir.empty()) throw std::invalid_argument("--out: required");
  if (!have_scenes) throw std::invalid_argument("--scenes: required");
  return c;
}

}  // namespace apm::experiments
