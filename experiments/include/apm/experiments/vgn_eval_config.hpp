#pragma once
// What a grasp-level evaluation of the grasp detectors runs (vgn_eval_run.hpp): VGN's protocol on
// scenes the training never saw. Each scene is the generator's (vgn_scene_data.hpp: a pile or a
// packed arrangement on the plane, settled in Bullet) drawn from the evaluation's own seed; it is
// observed by max(view_counts) random views drawn as the generator draws them, and for each view
// count v the TSDF of the first v views goes to each detector, whose top grasp our judge executes.
#include <cstdint>
#include <string>
#include <vector>

#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_data_run.hpp"

namespace apm::experiments {

enum class VgnEvalDetector { Geometric, Vgn };  // core::AntipodalGraspDetector, core::VgnGraspDetector
// "geometric", "vgn"; the reverse throws std::invalid_argument naming the value.
[[nodiscard]] const char* vgnEvalDetectorName(VgnEvalDetector detector);
[[nodiscard]] VgnEvalDetector vgnEvalDetectorFromName(const std::string& name);

struct VgnEvalConfig {
  std::string weights_path;          // the learnt detector's .vgnw (io/vgn_weights.hpp); needed
                                     // only when detectors holds Vgn
  std::string out_path;              // the JSON of every record (vgn_eval_json.hpp)
  std::uint64_t scenes = 200;        // scene indices [0, scenes)
  std::uint64_t seed = 1000000;      // scene k depends on (seed, k) alone; never a training seed
  VgnKindChoice kind = VgnKindChoice::Both;  // Both: even scenes pile, odd scenes packed
  int threads = 2;                   // scenes in parallel; the results do not depend on it
  double quality_threshold = 0.8;    // q_th of both detectors (the paper's best)
  std::vector<int> view_counts{1, 6};  // each in [1, kMaxViews], no repeats
  std::vector<VgnEvalDetector> detectors{VgnEvalDetector::Geometric, VgnEvalDetector::Vgn};
  VgnDataConfig data;                // the protocol: workspace, objects, views, camera, judge

  static constexpr int kMaxViews = 64;

  [[nodiscard]] int maxViewCount() const;      // the views drawn per scene
  [[nodiscard]] std::string validate() const;  // empty when usable, else the fields at fault
};

}  // namespace apm::experiments
