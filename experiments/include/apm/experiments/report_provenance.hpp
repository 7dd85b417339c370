#pragma once
// What shaped a set of episodes: the commits that produced them and each distinct configuration
// (every config an episode stores: runner, scene generator, depth noise, camera, motion, grasp
// execution with its judge, policy with its detector), so a table names its own provenance.
#include <cstddef>
#include <string>
#include <vector>

#include "apm/experiments/episode_result.hpp"

namespace apm::experiments {

struct ConfigGroup {
  // The stored config without its "commit" field, every "seed" field (derived from the
  // episode's seed) reading "per episode".
  std::string config_json;
  std::vector<std::string> cells;   // "<scene kind> / <cell label>", sorted, each once
  std::size_t episodes = 0;
};

struct Provenance {
  std::vector<std::pair<std::string, std::size_t>> commits;  // commit -> episodes, sorted
  std::vector<ConfigGroup> configs;                          // in order of first cell
  std::size_t unparsable = 0;  // episodes whose config_json is not a JSON object
};

// Independent of the order of `results`.
[[nodiscard]] Provenance provenanceOf(const std::vector<EpisodeResult>& results);

// The "Provenance" section of results.md: commits with episode counts, and per configuration
// its cells and its number in configs.json.
[[nodiscard]] std::string provenanceMarkdown(const Provenance& p);

// configs.json: [{"config": {...}, "cells": [...], "episodes": n}, ...], the same numbering.
[[nodiscard]] std::string provenanceConfigsJson(const Provenance& p);

}  // namespace apm::experiments
