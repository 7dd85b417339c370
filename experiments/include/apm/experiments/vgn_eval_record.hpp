#pragma once
// One evaluation record: one scene, one view count, one detector, and what its top grasp did
// when our judge executed it on the settled scene, under both success criteria.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "apm/core/grasp.hpp"
#include "apm/experiments/vgn_data_config.hpp"
#include "apm/experiments/vgn_eval_config.hpp"

namespace apm::experiments {

// The judge's verdicts (sim::GraspJudgement) and NoGrasp: no grasp reached q_th.
enum class VgnEvalOutcome { Success, Slipped, Collided, Missed, NoGrasp };
// "success", "slipped", "collided", "missed", "no_grasp".
[[nodiscard]] const char* vgnEvalOutcomeName(VgnEvalOutcome outcome);

struct VgnEvalRecord {
  std::uint64_t scene_index = 0;
  std::uint64_t scene_seed = 0;
  VgnSceneKind kind = VgnSceneKind::Pile;
  int objects = 0;                     // in the settled scene
  int views = 0;                       // the first this many of the scene's views
  VgnEvalDetector detector = VgnEvalDetector::Geometric;
  std::size_t grasps = 0;              // the detector's grasps at q_th
  std::optional<core::Grasp> top;      // the best one, in our frame (world)
  int target_object = -1;              // the object nearest the top grasp's centre: its lift counts
  VgnEvalOutcome outcome = VgnEvalOutcome::NoGrasp;  // the physical criterion
  std::string judge_detail;            // the judge's words (empty for NoGrasp)
  // The reference criterion (the arm teleported, fingers not fully closed after the lift):
  // false for NoGrasp.
  bool reference_success = false;
  std::string reference_detail;        // the judge's words for it (empty for NoGrasp)
  double detection_ms = 0.0;           // wall time of detect(); the only field that varies by run

  // Every field but detection_ms (the determinism check).
  [[nodiscard]] bool sameResult(const VgnEvalRecord& other) const;
};

}  // namespace apm::experiments
