#pragma once
// A bar chart of SR, AR and GFR per cell, one panel per scene kind, with the 95% Wilson
// intervals as error bars. Plain SVG 1.1 written by hand; deterministic text.
#include <string>
#include <vector>

#include "apm/experiments/report.hpp"

namespace apm::experiments {

// `cells` as summarize() returns them.
[[nodiscard]] std::string ratesSvg(const std::vector<CellSummary>& cells);

}  // namespace apm::experiments
