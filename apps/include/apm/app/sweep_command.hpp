#pragma once
// `actpermoma-sweep run|report|status`: runs a sweep of episodes into a results database, turns
// the database into the report files, or prints what it holds. The main owns the episode
// function (it needs the robot model) and the stop flag; this is everything else.
//
//   run    --db PATH --episodes N [--policies naive,random,breyer,actpermoma,...]
//          [--scenes simple,complex,complex_hard] [--seed-start S] [--threads T]
//          [--quality 0.7,0.9] [--stable-window 1,5] [--ig-weight 0.2,3] [--momentum 0,700]
//          [--dry-run]
//          Each override value adds one cell per policy (Table I's rows); the policy defaults
//          are always a cell. Override flags take lists and may be repeated. Already stored episodes are skipped, so rerunning resumes.
//   report --db PATH --out DIR     episodes.csv, summary.csv, results.md, configs.json, rates.svg
//   status --db PATH               episodes per scene kind and cell
//
// Exit codes: 0 done, 1 a runtime error or failed episodes (rerun retries them), 2 a bad
// command line (the message names the argument), 130 stopped by the stop flag.
#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "apm/experiments/episode_runner.hpp"

namespace apm::app {

// `args` without the program name. `episode` is only called by `run` (a main may build its
// runner lazily). `stop` (may be null) is the flag installSweepSignalHandler sets.
int runSweepCommand(const std::vector<std::string>& args,
                    const experiments::EpisodeFunction& episode, std::ostream& out,
                    std::ostream& err, std::atomic<bool>* stop = nullptr);

// SIGINT and SIGTERM: the first sets `stop` (running episodes finish and are kept, nothing new
// starts); the second exits at once with status 130. `stop` must outlive the process's use of
// the handler (a static or a variable of main).
void installSweepSignalHandler(std::atomic<bool>& stop);

}  // namespace apm::app
