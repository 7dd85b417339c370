#include "apm/core/grasp_stability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apm::core {

std::string GraspStabilityConfig::validate() const {
  std::ostringstream err;
  if (window_steps < 1 || window_steps > 1000) err << "window_steps must be in [1, 1000]; ";
  if (!(quality_threshold >= 0.0 && quality_threshold <= 1.0))
    err << "quality_threshold must be in [0, 1]; ";
  if (match_radius_vox < 0 || match_radius_vox > 10) err << "match_radius_vox must be in [0, 10]; ";
  return err.str();
}

GraspStabilityTracker::GraspStabilityTracker(const Config& config) : config_(config) {
  if (const std::string err = config_.validate(); !err.empty())
    throw std::invalid_argument("GraspStabilityTracker::Config: " + err);
}

std::vector<Grasp> GraspStabilityTracker::update(const std::vector<Grasp>& grasps) {
  std::vector<Entry> now;
  now.reserve(grasps.size());
  for (const Grasp& g : grasps) now.push_back({g.voxel, g.quality});
  history_.push_back(std::move(now));
  while (history_.size() > static_cast<std::size_t>(config_.window_steps)) history_.pop_front();

  struct Ranked {
    Grasp grasp;
    double rank_quality;
  };
  std::vector<Ranked> ranked;
  if (history_.size() < static_cast<std::size_t>(config_.window_steps)) return {};
  const double th = config_.quality_threshold;
  const bool every_step = config_.rule == Config::Rule::kEveryStep;
  for (const Grasp& g : grasps) {
    // This step counts with g's own quality; earlier steps with their best match near g.
    bool ok = every_step ? g.quality >= th : g.quality > 0.0;
    double sum = g.quality;
    for (std::size_t s = 0; ok && s + 1 < history_.size(); ++s) {
      const std::vector<Entry>& step = history_[s];
      double best = 0.0;  // this step's best quality near g's voxel, 0 if none
      for (const Entry& e : step)
        if ((e.voxel - g.voxel).cwiseAbs().maxCoeff() <= config_.match_radius_vox)
          best = std::max(best, e.quality);
      if (every_step ? !(best >= th) : !(best > 0.0)) {
        ok = false;
        break;
      }
      sum += best;
    }
    const double mean = sum / double(history_.size());
    if (ok && (every_step || mean > th)) ranked.push_back({g, every_step ? g.quality : mean});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.rank_quality != b.rank_quality) return a.rank_quality > b.rank_quality;
    return std::lexicographical_compare(a.grasp.voxel.data(), a.grasp.voxel.data() + 3,
                                        b.grasp.voxel.data(), b.grasp.voxel.data() + 3);
  });
  std::vector<Grasp> stable;
  stable.reserve(ranked.size());
  for (Ranked& r : ranked) stable.push_back(std::move(r.grasp));
  return stable;
}

}  // namespace apm::core
