#pragma once
// A stand-in for the episode runner: a pure function of the spec (outcome from seed % 7, the
// numbers from the seed and the overrides), so any thread count must store the same rows.
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/episode_result.hpp"

namespace apm::test {

inline experiments::EpisodeResult syntheticEpisode(const experiments::EpisodeSpec& spec,
                                                   bool sleep = true) {
  using experiments::EpisodeOutcome;
  if (sleep) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  experiments::EpisodeResult r;
  r.spec = spec;
  r.outcome = static_cast<EpisodeOutcome>(spec.seed % 7);
  r.detail = "synthetic, seed " + std::to_string(spec.seed) + ", \"quoted\", with comma";
  r.views = static_cast<int>(spec.seed % 13) + 1;
  r.base_distance_m = 0.25 * static_cast<double>(spec.seed % 11) +
                      spec.overrides.quality_threshold.value_or(0.0) +
                      0.1 * static_cast<double>(spec.scene_kind);
  r.steps = r.views + 2;
  if (r.outcome != EpisodeOutcome::Abort)
    r.attempts.push_back({r.steps - 1, 0.5 + 0.01 * static_cast<double>(spec.seed % 50),
                          r.outcome, "synthetic", r.outcome, "synthetic"});
  r.plan_ms_mean = 10.0 + static_cast<double>(spec.seed % 5);
  r.plan_ms_max = 2.0 * r.plan_ms_mean;
  r.wall_s = 1.0 / 3.0 + static_cast<double>(spec.seed % 3);
  r.config_json = experiments::toJson(spec).dump();
  return r;
}

}  // namespace apm::test
