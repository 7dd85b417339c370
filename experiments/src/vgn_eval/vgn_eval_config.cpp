#include "apm/experiments/vgn_eval_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apm::experiments {

const char* vgnEvalDetectorName(VgnEvalDetector detector) {
  return detector == VgnEvalDetector::Vgn ? "vgn" : "geometric";
}

VgnEvalDetector vgnEvalDetectorFromName(const std::string& name) {
  if (name == "geometric") return VgnEvalDetector::Geometric;
  if (name == "vgn") return VgnEvalDetector::Vgn;
  throw std::invalid_argument("detector: expected geometric or vgn, got '" + name + "'");
}

int VgnEvalConfig::maxViewCount() const {
  return view_counts.empty() ? 0 : *std::max_element(view_counts.begin(), view_counts.end());
}

namespace {

template <typename T>
bool hasRepeats(std::vector<T> values) {
  std::sort(values.begin(), values.end());
  return std::adjacent_find(values.begin(), values.end()) != values.end();
}

}  // namespace

std::string VgnEvalConfig::validate() const {
  std::string err;
  const bool needs_weights =
      std::find(detectors.begin(), detectors.end(), VgnEvalDetector::Vgn) != detectors.end();
  if (needs_weights && weights_path.empty()) err += "weights_path must be set for vgn; ";
  if (threads < 1) err += "threads must be >= 1; ";
  if (!(quality_threshold >= 0.0 && quality_threshold <= 1.0))
    err += "quality_threshold must lie in [0, 1]; ";
  if (view_counts.empty()) err += "view_counts must not be empty; ";
  for (const int v : view_counts)
    if (v < 1 || v > kMaxViews)
      err += "view_counts: " + std::to_string(v) + " not in [1, " + std::to_string(kMaxViews) + "]; ";
  if (hasRepeats(view_counts)) err += "view_counts must not repeat; ";
  if (detectors.empty()) err += "detectors must not be empty; ";
  if (hasRepeats(detectors)) err += "detectors must not repeat; ";
  if (data.grid_resolution != 40) err += "data.grid_resolution must be 40 (the network's grid); ";
  if (const std::string e = data.validate(); !e.empty()) err.append("data: ").append(e);
  return err;
}

}  // namespace apm::experiments
