// actpermoma-sweep: the paper's experiments (Tables I and II) as sweeps of simulated episodes
// into a SQLite database, and the reports made from it (a thin main over apm_app).
// The robot description and the reachability map are found through DataPaths ($APM_DATA_DIR,
// the install prefix, the cache; see apm/app/data_paths.hpp), loaded only when episodes run.
#include <atomic>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "apm/app/data_paths.hpp"
#include "apm/app/robot_data.hpp"
#include "apm/app/sweep_command.hpp"

namespace {

bool asksForHelp(const std::vector<std::string>& args) {
  for (const std::string& a : args)
    if (a == "--help" || a == "help") return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  static std::atomic<bool> stop{false};
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const bool help = asksForHelp(args);
    const bool runs = !help && !args.empty() && args.front() == "run";
    // Resolved up front so `run` states its data before the first episode, and a bad
    // APM_DATA_DIR fails before anything starts.
    const apm::app::DataPaths paths = runs ? apm::app::resolveDataPaths() : apm::app::DataPaths{};
    if (runs) std::cerr << apm::app::dataPathsLine(paths) << "\n";
    std::once_flag once;
    std::shared_ptr<const apm::experiments::EpisodeRunner> runner;
    const apm::experiments::EpisodeFunction episode = [&](const apm::experiments::EpisodeSpec& spec) {
      std::call_once(once, [&] { runner = apm::app::makeEpisodeRunner(paths, std::cerr); });
      return runner->run(spec);
    };
    apm::app::installSweepSignalHandler(stop);
    const int code = apm::app::runSweepCommand(args, episode, std::cout, std::cerr, &stop);
    if (help) std::cout << "\n" << apm::app::describeDataPaths(apm::app::resolveDataPaths());
    return code;
  } catch (const std::exception& e) {
    std::cerr << "actpermoma-sweep: " << e.what() << "\n";
    return 1;
  }
}
