#include "apm/experiments/vgn_eval_cli.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace apm::experiments {

std::string vgnEvalUsage() {
  return "usage: actpermoma-vgn-eval --weights FILE --out FILE.json [--scenes 200] [--seed 1000000]\n"
         "                           [--kind pile|packed|both] [--threads 2] [--quality 0.8]\n"
         "                           [--views 1,6] [--detectors geometric,vgn]\n"
         "                           [--view-mode vgn|robot]\n"
         "Grasp-level evaluation on scenes the training never saw (VGN's protocol): per scene,\n"
         "the TSDF of the first v of its random views, each detector's top grasp over the whole\n"
         "workspace, executed by the Bullet judge. Prints success and no-grasp rates per detector\n"
         "and view count; FILE.json holds every record and the configuration.\n"
         "  --weights FILE     the learnt detector's .vgnw (needed for vgn)\n"
         "  --out FILE.json    the records, the summary and the configuration\n"
         "  --scenes N         scenes 0..N-1 (default 200)\n"
         "  --seed S           scene k depends on (S, k) alone (default 1000000; training used 1, 2)\n"
         "  --kind K           pile, packed or both (even scenes pile; default both)\n"
         "  --threads T        scenes in parallel (default 2; results do not depend on it)\n"
         "  --quality Q        q_th of both detectors, in [0, 1] (default 0.8)\n"
         "  --views LIST       view counts, comma-separated, each 1-64 (default 1,6)\n"
         "  --detectors LIST   geometric, vgn or both, comma-separated (default geometric,vgn)\n"
         "  --view-mode M      vgn (VGN's cameras, default) or robot (the TIAGo head camera as\n"
         "                     an episode moves it, the episodes' camera)\n";
}

namespace {

std::uint64_t unsignedValue(const std::string& option, const std::string& text, std::uint64_t lo,
                            std::uint64_t hi) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi)
    throw std::invalid_argument(option + ": expected an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "], got '" + text + "'");
  return v;
}

double unitValue(const std::string& option, const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !(v >= 0.0 && v <= 1.0))
    throw std::invalid_argument(option + ": expected a number in [0, 1], got '" + text + "'");
  return v;
}

std::vector<std::string> commaList(const std::string& option, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (std::size_t comma; (comma = text.find(',', start)) != std::string::npos; start = comma + 1)
    items.push_back(text.substr(start, comma - start));
  items.push_back(text.substr(start));
  for (const std::string& item : items)
    if (item.empty()) throw std::invalid_argument(option + ": empty item in '" + text + "'");
  std::vector<std::string> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument(option + ": repeated item in '" + text + "'");
  return items;
}

std::vector<int> viewList(const std::string& option, const std::string& text) {
  std::vector<int> views;
  for (const std::string& item : commaList(option, text))
    views.push_back(static_cast<int>(
        unsignedValue(option, item, 1, static_cast<std::uint64_t>(VgnEvalConfig::kMaxViews))));
  return views;
}

std::vector<VgnEvalDetector> detectorList(const std::string& option, const std::string& text) {
  std::vector<VgnEvalDetector> detectors;
  for (const std::string& item : commaList(option, text)) {
    if (item != "geometric" && item != "vgn")
      throw std::invalid_argument(option + ": expected geometric or vgn, got '" + item + "'");
    detectors.push_back(vgnEvalDetectorFromName(item));
  }
  return detectors;
}

VgnKindChoice kindValue(const std::string& option, const std::string& text) {
  if (text != "pile" && text != "packed" && text != "both")
    throw std::invalid_argument(option + ": expected pile, packed or both, got '" + text + "'");
  return vgnKindChoiceFromName(text);
}

VgnViewMode viewModeValue(const std::string& option, const std::string& text) {
  try {
    return vgnViewModeFromName(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

}  // namespace

std::optional<VgnEvalConfig> parseVgnEvalArgs(const std::vector<std::string>& args) {
  VgnEvalConfig c;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") return std::nullopt;
    if (i + 1 >= args.size()) throw std::invalid_argument(a + ": unknown option or missing value");
    const std::string& v = args[++i];
    if (a == "--weights") c.weights_path = v;
    else if (a == "--out") c.out_path = v;
    else if (a == "--scenes") c.scenes = unsignedValue(a, v, 1, 1000000);
    else if (a == "--seed") c.seed = unsignedValue(a, v, 0, std::numeric_limits<std::uint64_t>::max());
    else if (a == "--kind") c.kind = kindValue(a, v);
    else if (a == "--threads") c.threads = static_cast<int>(unsignedValue(a, v, 1, 256));
    else if (a == "--quality") c.quality_threshold = unitValue(a, v);
    else if (a == "--views") c.view_counts = viewList(a, v);
    else if (a == "--detectors") c.detectors = detectorList(a, v);
    else if (a == "--view-mode") {
      if (viewModeValue(a, v) == VgnViewMode::Robot) c.data.useRobotViews();
    }
    else throw std::invalid_argument(a + ": unknown option (see --help)");
  }
  if (c.out_path.empty()) throw std::invalid_argument("--out: required");
  const bool vgn = std::find(c.detectors.begin(), c.detectors.end(), VgnEvalDetector::Vgn) !=
                   c.detectors.end();
  if (vgn && c.weights_path.empty())
    throw std::invalid_argument("--weights: required for the vgn detector");
  return c;
}

}  // namespace apm::experiments
