#include "apm/experiments/vgn_eval_record.hpp"

namespace apm::experiments {

const char* vgnEvalOutcomeName(VgnEvalOutcome outcome) {
  switch (outcome) {
    case VgnEvalOutcome::Success: return "success";
    case VgnEvalOutcome::Slipped: return "slipped";
    case VgnEvalOutcome::Collided: return "collided";
    case VgnEvalOutcome::Missed: return "missed";
    case VgnEvalOutcome::NoGrasp: return "no_grasp";
  }
  return "no_grasp";
}

namespace {

bool sameGrasp(const std::optional<core::Grasp>& a, const std::optional<core::Grasp>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->T_W_G.matrix() == b->T_W_G.matrix() && a->quality == b->quality &&
         a->width_m == b->width_m && a->voxel == b->voxel;
}

}  // namespace

bool VgnEvalRecord::sameResult(const VgnEvalRecord& o) const {
  return scene_index == o.scene_index && scene_seed == o.scene_seed && kind == o.kind &&
         objects == o.objects && views == o.views && detector == o.detector &&
         grasps == o.grasps && sameGrasp(top, o.top) && target_object == o.target_object &&
         outcome == o.outcome && judge_detail == o.judge_detail &&
         reference_success == o.reference_success && reference_detail == o.reference_detail;
}

}  // namespace apm::experiments
