#pragma once
// The evaluation's table: one row per detector and view count.
#include <cstddef>
#include <string>
#include <vector>

#include "apm/experiments/vgn_eval_config.hpp"
#include "apm/experiments/vgn_eval_record.hpp"

namespace apm::experiments {

struct VgnEvalSummaryRow {
  VgnEvalDetector detector = VgnEvalDetector::Geometric;
  int views = 0;
  std::size_t scenes = 0;
  std::size_t with_grasp = 0;        // some grasp reached q_th
  std::size_t successes = 0;            // under the physical criterion
  std::size_t reference_successes = 0;  // under the reference criterion
  std::size_t slipped = 0, collided = 0, missed = 0;
  double mean_detection_ms = 0.0;    // NaN without scenes
  double p50_detection_ms = 0.0;     // the median (mean of the middle two for an even count)

  [[nodiscard]] double successRate() const;         // of all scenes (NaN without scenes)
  [[nodiscard]] double successRateWithGrasp() const;  // of the scenes with a grasp (NaN: none)
  [[nodiscard]] double noGraspRate() const;         // of all scenes
  [[nodiscard]] double referenceSuccessRate() const;  // of all scenes, reference criterion
};

// Rows in config order (detectors within view counts); records of other pairs are ignored.
[[nodiscard]] std::vector<VgnEvalSummaryRow> summarizeVgnEval(
    const VgnEvalConfig& config, const std::vector<VgnEvalRecord>& records);

// A fixed-width text table with 95% Wilson intervals for the rates.
[[nodiscard]] std::string formatVgnEvalTable(const std::vector<VgnEvalSummaryRow>& rows);

}  // namespace apm::experiments
