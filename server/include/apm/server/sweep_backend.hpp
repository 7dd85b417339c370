#pragma once
// What the server asks of whatever runs sweeps (many episodes: policies x scene kinds x seeds x
// override sets, the paper's tables): apps/ gives it the experiments' sweep over the simulator,
// storing each episode in a results database as it finishes, so a sweep resumes where it stopped.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace apm::server {

struct SweepCounts {
  std::size_t planned = 0;  // episodes in the plan
  std::size_t skipped = 0;  // already stored when this run started
  std::size_t done = 0;     // run and stored by this run
  std::size_t failed = 0;   // threw in this run (not stored; a later run retries them)
  double elapsed_s = 0.0;   // of this run
};

class SweepBackend {
 public:
  virtual ~SweepBackend() = default;
  // The spec with every default filled in, plus "planned" (its episode count) and "cells".
  // Throws ApiError 400 (wrong type, unknown field) or 422 (out of range), naming the field.
  [[nodiscard]] virtual nlohmann::json plan(const nlohmann::json& spec) const = 0;
  // Runs the planned spec's episodes not stored yet, until done or `stop` is set (running
  // episodes finish and are stored). on_progress after every episode, one call at a time.
  virtual SweepCounts run(const nlohmann::json& planned_spec, std::atomic<bool>& stop,
                          const std::function<void(const SweepCounts&)>& on_progress) const = 0;
  // The stored results of the spec's episodes: "json" (cells with SR/AR/GFR and intervals),
  // "csv" (one row per cell), "md" (laid out like the paper's tables), "episodes.csv".
  [[nodiscard]] virtual std::string results(const nlohmann::json& planned_spec,
                                            const std::string& format) const = 0;
};

}  // namespace apm::server
