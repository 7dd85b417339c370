// actpermoma-sweep: the paper's experiments (Tables I and II) as sweeps of simulated episodes
// into a SQLite database, and the reports made from it (a thin main over apm_app).
// The reachability map is read from $APM_REACHABILITY or cache/reachability_tiago_dual.bin
// (built there first if missing), only when episodes actually run.
#include <atomic>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "apm/app/episode_command.hpp"
#include "apm/app/sweep_command.hpp"

int main(int argc, char** argv) {
  static std::atomic<bool> stop{false};
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    std::once_flag once;
    std::shared_ptr<const apm::experiments::EpisodeRunner> runner;
    const apm::experiments::EpisodeFunction episode = [&](const apm::experiments::EpisodeSpec& spec) {
      std::call_once(once, [&] {
        const char* env = std::getenv("APM_REACHABILITY");
        runner = apm::app::makeEpisodeRunner(env ? env : apm::app::kDefaultReachabilityPath,
                                             std::cerr);
      });
      return runner->run(spec);
    };
    apm::app::installSweepSignalHandler(stop);
    return apm::app::runSweepCommand(args, episode, std::cout, std::cerr, &stop);
  } catch (const std::exception& e) {
    std::cerr << "actpermoma-sweep: " << e.what() << "\n";
    return 1;
  }
}
