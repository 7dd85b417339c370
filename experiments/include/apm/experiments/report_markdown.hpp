#pragma once
// The results as a Markdown document laid out like the paper's Tables I and II: one section per
// scene kind ("Simple scenes", "Complex scenes", "Complex scenes (hard grasps)"), one row per
// cell with SR, AR, GFR (%, 95% Wilson interval), d_total and v_total (mean ± sample std), and
// the paper's numbers for that cell and scene kind side by side; then the outcome breakdown and
// timing per cell.
#include <string>
#include <vector>

#include "apm/experiments/report.hpp"

namespace apm::experiments {

// `cells` as summarize() returns them; deterministic text.
[[nodiscard]] std::string markdownReport(const std::vector<CellSummary>& cells);

}  // namespace apm::experiments
