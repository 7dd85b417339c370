#pragma once
// The paper's numbers (Jauhri, Lueth, Chalvatzaki: ActPerMoMa), copied from its Table II
// (comparison with baselines: simple, complex, complex hard-grasp scenes) and Table I (ablations
// and hyperparameter study, complex scenes; its defaults [†]: Quality=0.8, StableGrasp=1,
// IGweight=0.2, momentum=800), keyed by our cell label and scene kind, for the reports to show
// side by side with ours.
//
// The paper reports the default ActPerMoMa on complex scenes twice with different numbers
// (Table II: SR 92.6, AR 2.2, GFR 5.2; Table I [†]: 92.6, 1.80, 5.6); both are kept.
#include <string>
#include <vector>

#include "apm/sim/scene.hpp"

namespace apm::experiments {

struct PaperRow {
  const char* table;     // "Table II" or "Table I"
  const char* approach;  // the row's name in the paper
  const char* cell;      // our cellLabel for it
  sim::SceneKind scene_kind;
  double sr, ar, gfr;    // % of episodes
  double d_mean, d_std;  // d_total (m)
  double v_mean, v_std;  // v_total
};

// Table II rows first (in the paper's order), then Table I.
[[nodiscard]] const std::vector<PaperRow>& paperRows();
// The rows for one cell and scene kind, Table II first; empty if the paper has none.
[[nodiscard]] std::vector<PaperRow> paperRowsFor(const std::string& cell, sim::SceneKind kind);

}  // namespace apm::experiments
