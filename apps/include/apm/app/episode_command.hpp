#pragma once
// `actpermoma episode`: one whole episode in the internal simulator, its outcome printed and its
// step-by-step log (every planning snapshot) written as JSON.
#include <memory>
#include <ostream>
#include <string>

#include "apm/app/command_line.hpp"
#include "apm/experiments/episode_runner.hpp"

namespace apm::app {

inline constexpr const char* kDefaultReachabilityPath = "cache/reachability_tiago_dual.bin";

// The runner over the shipped robot model and the reachability map cached at `path` (built and
// saved there first when missing or unusable; progress on `log`). Throws std::runtime_error.
std::shared_ptr<const experiments::EpisodeRunner> makeEpisodeRunner(
    const std::string& reachability_path, std::ostream& log,
    experiments::EpisodeRunnerConfig config = {});

// Flags: --policy NAME --scene KIND --seed N [--views N] [--reachability PATH] [--out DIR].
int runEpisodeCommand(const CommandLine& cl, std::ostream& out, std::ostream& log);

}  // namespace apm::app
