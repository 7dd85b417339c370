#pragma once
// Grasp stability over time (paper section II-C and II-E): a grasp is used only if a grasp was
// predicted for the same TSDF voxel (or one within match_radius_vox, Chebyshev) with a high
// quality in each of the last n_stab steps, so noisy grasps that come and go are filtered out.
//
// Rules: kEveryStep (the paper's text): quality >= q_th at every step of the window.
// kWindowMean (the reference code, which keeps the last n_stab quality volumes): a match at every
// step of the window (any quality > 0) and the mean of the matched qualities > q_th. A step's
// match for a voxel is its best grasp within the radius; stable grasps rank by that mean (the
// reference sorts them by it). The default is the reference's rule (the same as kEveryStep for
// n_stab = 1 but for a quality of exactly q_th).
// Defaults: n_stab = 1 and q_th = 0.8, the paper's best setting (active_grasp: 12 and 0.9).
// reset() forgets the history (after a failed grasp, when the TSDF is reset).
#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "apm/core/grasp.hpp"

namespace apm::core {

struct GraspStabilityConfig {
  enum class Rule { kEveryStep, kWindowMean };
  int window_steps = 1;            // n_stab
  double quality_threshold = 0.8;  // q_th
  int match_radius_vox = 1;        // voxels this close count as the same grasp
  Rule rule = Rule::kWindowMean;    // the reference code's rule

  [[nodiscard]] std::string validate() const;  // empty when usable, else the offending field
  bool operator==(const GraspStabilityConfig&) const = default;
};

class GraspStabilityTracker {
 public:
  using Config = GraspStabilityConfig;

  // Throws std::invalid_argument if config.validate() fails.
  explicit GraspStabilityTracker(const Config& config = Config{});

  // Records this step's detections and returns those that are stable now: quality descending
  // (kWindowMean: the window mean), then voxel (x, y, z lexicographic), then input order. Their
  // quality is this step's.
  std::vector<Grasp> update(const std::vector<Grasp>& grasps);
  void reset() { history_.clear(); }

  // Steps recorded (at most window_steps).
  [[nodiscard]] std::size_t steps() const { return history_.size(); }
  [[nodiscard]] const Config& config() const { return config_; }

 private:
  struct Entry {
    Eigen::Vector3i voxel;
    double quality;
  };
  Config config_;
  std::deque<std::vector<Entry>> history_;  // oldest first, this step last
};

}  // namespace apm::core
