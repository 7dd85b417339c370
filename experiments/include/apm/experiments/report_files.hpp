#pragma once
// Writes the report files of a set of episodes into one directory:
//   episodes.csv (every episode), summary.csv (per scene kind and cell), results.md (the
//   paper-style tables with the paper's numbers, then the commits and configurations that made
//   them), configs.json (each distinct configuration in full), rates.svg (SR/AR/GFR bars with
//   95% intervals).
#include <filesystem>
#include <vector>

#include "apm/experiments/episode_result.hpp"

namespace apm::experiments {

// Creates `dir` if needed. Each file is written to a temporary name and renamed, so a reader
// never sees half a file. Throws std::runtime_error naming the file that could not be written.
void writeReportFiles(const std::filesystem::path& dir, const std::vector<EpisodeResult>& results);

}  // namespace apm::experiments
