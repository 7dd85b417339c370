#pragma once
// A grasp-level evaluation: scenes [0, scenes) of vgn_eval_scene.hpp through
// vgn_eval_judge.hpp, parallel over scenes (each thread with its own renderer). Every scene's
// records depend on (seed, index) and the config alone, and come back ordered by scene, so the
// result is the same whatever the thread count (detection times aside).
#include <ostream>
#include <string>
#include <vector>

#include "apm/experiments/vgn_eval_config.hpp"
#include "apm/experiments/vgn_eval_record.hpp"

namespace apm::experiments {

struct VgnEvalRun {
  std::vector<VgnEvalRecord> records;  // by scene, then view count, then detector (config order)
  std::string weights_sha256;          // of the weights file; empty when no detector needs it
  double seconds = 0.0;                // wall time
};

// One line per finished scene on `log`. Throws std::invalid_argument for a bad config,
// std::runtime_error for weights that cannot be read (the path named); a worker's error stops the
// others after their current scene and is rethrown.
[[nodiscard]] VgnEvalRun runVgnEval(const VgnEvalConfig& config, std::ostream& log);

}  // namespace apm::experiments
