#pragma once
// CSV exports (RFC 4180: comma separated, a header row, fields with a comma, quote or line break
// quoted with doubled quotes; "\n" line ends). Numbers are locale-independent.
#include <string>
#include <vector>

#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/report.hpp"

namespace apm::experiments {

// One field, quoted when it needs to be.
[[nodiscard]] std::string csvField(const std::string& value);

// One row per episode, every field (overrides empty when unset), sorted by scene kind, cell
// label, seed; reals in shortest round-trip form, so the file reproduces the database exactly.
[[nodiscard]] std::string episodesCsv(const std::vector<EpisodeResult>& results);

// One row per CellSummary in the given order: rates and intervals in %, means and sample stds,
// the outcome counts; 4 decimals; an undefined std (n < 2) is an empty field.
[[nodiscard]] std::string summaryCsv(const std::vector<CellSummary>& cells);

}  // namespace apm::experiments
