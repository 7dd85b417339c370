#include "apm/app/sweep_command.hpp"

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>

#include <unistd.h>

#include "apm/app/command_line.hpp"
#include "apm/experiments/report.hpp"
#include "apm/experiments/report_files.hpp"
#include "apm/experiments/result_store.hpp"
#include "apm/experiments/sweep.hpp"

namespace apm::app {
namespace {

namespace ex = apm::experiments;

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitStopped = 130;  // the shell's code for "ended by SIGINT"

constexpr const char* kUsage =
    "usage: actpermoma-sweep <command> [options]\n"
    "  run    --db PATH --episodes N [--policies LIST] [--scenes LIST] [--seed-start S]\n"
    "         [--threads T] [--quality LIST] [--stable-window LIST] [--ig-weight LIST]\n"
    "         [--momentum LIST] [--views LIST] [--grasp-rules LIST] [--baseline-arms LIST]\n"
    "         [--exec-check LIST] [--grasp-choices LIST] [--table-check LIST] [--criteria LIST]\n"
    "         [--detectors LIST] [--presets LIST] [--dry-run]\n"
    "         policies: naive,random,breyer,actpermoma,actpermoma_ig_only,actpermoma_no_weights\n"
    "                   (default naive,random,breyer,actpermoma: Table II)\n"
    "         scenes:   simple,complex,complex_hard,complex_occluded (default: the first three)\n"
    "         criteria: reference,physical: which success criterion decides each episode and\n"
    "                   its retries, one cell per policy each (default reference; both are\n"
    "                   scored and stored either way)\n"
    "         detectors: geometric,vgn: the policies' grasp detector, one cell per policy each\n"
    "                   (default geometric; vgn cells are labelled \"actpermoma vgn\" and run the\n"
    "                   weights models/vgn/actpermoma_vgn.vgnw found like the robot data)\n"
    "         presets: reference,robot: the episodes' setup, one cell per policy each (default\n"
    "                   reference: the authors' experiment; robot cells are labelled\n"
    "                   \"actpermoma robot\")\n"
    "         setup overrides: --views N, --grasp-rules any,side_only,actpermoma_side_only,\n"
    "                   --baseline-arms reference,ranked,local_yaw, --exec-check on,off,\n"
    "                   --grasp-choices best_reach,best_quality_reachable (ActPerMoMa's grasp),\n"
    "                   --table-check on,off (the open gripper kept above the table)\n"
    "         each override value adds one cell per policy (Table I's rows); an override flag\n"
    "         takes a list and may be repeated; episodes already\n"
    "         in the database are skipped, so rerunning a command resumes it\n"
    "  report --db PATH --out DIR   writes episodes.csv, summary.csv, results.md, configs.json, rates.svg\n"
    "  status --db PATH             episodes per scene kind and cell\n"
    "  run finds the robot description and the reachability map in $APM_DATA_DIR, the install\n"
    "  prefix or the cache ($APM_CACHE_DIR, else ~/.cache/actpermoma); --help lists them\n";

// A bad command line: exit code 2.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The override flags may be repeated ("--quality 0.7 --quality 0.9") as well as listed
// ("--quality 0.7,0.9"): repeats are joined into one list before the strict parser, which
// rejects every other flag given twice.
std::vector<std::string> joinRepeatedOverrides(const std::vector<std::string>& args) {
  static const std::vector<std::string> kRepeatable = {
      "quality", "stable-window", "ig-weight", "momentum", "views", "grasp-rules", "baseline-arms",
      "exec-check", "grasp-choices", "table-check"};
  std::vector<std::string> out;
  std::map<std::string, std::size_t> slot;  // flag -> index of its value in `out`
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string name;
    std::string value;
    bool matched = false;
    for (const std::string& flag : kRepeatable) {
      if (args[i] == "--" + flag && i + 1 < args.size()) {
        name = flag;
        value = args[i + 1];
        matched = true;
      } else if (args[i].rfind("--" + flag + "=", 0) == 0) {
        name = flag;
        value = args[i].substr(flag.size() + 3);
      }
      if (!name.empty()) break;
    }
    if (name.empty()) {
      out.push_back(args[i]);
      continue;
    }
    if (matched) ++i;
    if (const auto it = slot.find(name); it != slot.end()) {
      out[it->second] += "," + value;
    } else {
      out.push_back("--" + name);
      out.push_back(value);
      slot[name] = out.size() - 1;
    }
  }
  return out;
}

std::vector<std::string> splitList(const CommandLine& cl, const std::string& flag) {
  std::vector<std::string> items;
  const std::string& text = cl.flags.at(flag);
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw UsageError("--" + flag + ": empty value in '" + text + "'");
    items.push_back(std::move(item));
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

std::vector<std::string> listOrEmpty(const CommandLine& cl, const std::string& flag) {
  return cl.flags.count(flag) ? splitList(cl, flag) : std::vector<std::string>{};
}

// Each list item through the same checks (and messages) as a single-valued flag.
std::vector<double> doubleList(const CommandLine& cl, const std::string& flag, double lo, double hi) {
  std::vector<double> values;
  if (!cl.flags.count(flag)) return values;
  for (const std::string& item : splitList(cl, flag)) {
    CommandLine one;
    one.flags[flag] = item;
    values.push_back(*doubleFlag(one, flag, lo, hi));
  }
  return values;
}

std::vector<int> intList(const CommandLine& cl, const std::string& flag, int lo, int hi) {
  std::vector<int> values;
  if (!cl.flags.count(flag)) return values;
  for (const std::string& item : splitList(cl, flag)) {
    CommandLine one;
    one.flags[flag] = item;
    values.push_back(static_cast<int>(*intFlag(one, flag, lo, hi)));
  }
  return values;
}

// A list of on/off switches ("on,off"), in the order given.
std::vector<bool> onOffList(const CommandLine& cl, const std::string& flag) {
  std::vector<bool> values;
  for (const std::string& item : listOrEmpty(cl, flag)) {
    if (item != "on" && item != "off")
      throw UsageError("--" + flag + ": '" + item + "' (expected on or off)");
    values.push_back(item == "on");
  }
  return values;
}

std::string requiredString(const CommandLine& cl, const std::string& flag) {
  const auto v = stringFlag(cl, flag);
  if (!v) throw UsageError(cl.command + " needs --" + flag);
  if (v->empty()) throw UsageError("--" + flag + ": empty value");
  return *v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A named value of a list flag, the flag named in its error.
template <class T>
T named(const std::string& value, const char* flag, T (*fromString)(const std::string&)) {
  try {
    return fromString(value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + flag + ": " + e.what());
  }
}

ex::SweepGrid gridFrom(const CommandLine& cl) {
  ex::SweepGrid grid;
  grid.policies = {"naive", "random", "breyer", "actpermoma"};
  if (cl.flags.count("policies")) {
    grid.policies.clear();
    for (const std::string& p : splitList(cl, "policies")) {
      if (!ex::isKnownPolicy(p))
        throw UsageError("--policies: unknown policy '" + p + "' (known: " + joined(ex::policyNames()) + ")");
      grid.policies.push_back(p);
    }
  }
  grid.scene_kinds = {sim::SceneKind::Simple, sim::SceneKind::Complex, sim::SceneKind::ComplexHard};
  if (cl.flags.count("scenes")) {
    grid.scene_kinds.clear();
    for (const std::string& s : splitList(cl, "scenes")) {
      try {
        grid.scene_kinds.push_back(sim::sceneKindFromName(s));
      } catch (const std::invalid_argument&) {
        throw UsageError("--scenes: unknown scene kind '" + s + "' (known: simple, complex, complex_hard, complex_occluded)");
      }
    }
  }
  if (cl.flags.count("criteria")) {
    grid.criteria.clear();
    for (const std::string& c : splitList(cl, "criteria")) {
      try {
        grid.criteria.push_back(ex::successCriterionFromString(c));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--criteria: ") + e.what());
      }
    }
  }
  if (cl.flags.count("detectors")) {
    grid.detectors.clear();
    for (const std::string& d : splitList(cl, "detectors")) {
      try {
        grid.detectors.push_back(ex::graspDetectorFromString(d));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--detectors: ") + e.what());
      }
    }
  }
  if (cl.flags.count("presets")) {
    grid.presets.clear();
    for (const std::string& p : splitList(cl, "presets")) grid.presets.push_back(named(p, "presets", ex::presetFromString));
  }
  if (!cl.flags.count("episodes")) throw UsageError("run needs --episodes N (seeds per cell)");
  grid.seeds = static_cast<std::uint64_t>(*intFlag(cl, "episodes", 1, 100'000'000));
  grid.seed_start = static_cast<std::uint64_t>(
      intFlag(cl, "seed-start", 0, std::numeric_limits<std::int64_t>::max() - 100'000'000).value_or(0));

  // One extra cell per value (Table I's rows), each overriding one hyperparameter.
  grid.override_sets = {ex::PolicyOverrides{}};
  const auto cell = [&grid](auto set) {
    ex::PolicyOverrides o;
    set(o);
    grid.override_sets.push_back(o);
  };
  for (const double q : doubleList(cl, "quality", 0.0, 1.0))
    cell([q](ex::PolicyOverrides& o) { o.quality_threshold = q; });
  for (const int n : intList(cl, "stable-window", 1, 1000))
    cell([n](ex::PolicyOverrides& o) { o.stable_window = n; });
  for (const double w : doubleList(cl, "ig-weight", 0.0, 1e6))
    cell([w](ex::PolicyOverrides& o) { o.ig_weight = w; });
  for (const double m : doubleList(cl, "momentum", 0.0, 1e9))
    cell([m](ex::PolicyOverrides& o) { o.momentum = m; });
  for (const int v : intList(cl, "views", 1, 1000))
    cell([v](ex::PolicyOverrides& o) { o.max_views = v; });
  for (const std::string& r : listOrEmpty(cl, "grasp-rules")) {
    const ex::GraspRule rule = named(r, "grasp-rules", ex::graspRuleFromString);
    cell([rule](ex::PolicyOverrides& o) { o.grasp_rule = rule; });
  }
  for (const std::string& a : listOrEmpty(cl, "baseline-arms")) {
    const ex::BaselineArms arms = named(a, "baseline-arms", ex::baselineArmsFromString);
    cell([arms](ex::PolicyOverrides& o) { o.baseline_arms = arms; });
  }
  for (const bool on : onOffList(cl, "exec-check"))
    cell([on](ex::PolicyOverrides& o) { o.exec_check = on; });
  for (const std::string& c : listOrEmpty(cl, "grasp-choices")) {
    const core::GraspChoice choice = named(c, "grasp-choices", ex::graspChoiceFromString);
    cell([choice](ex::PolicyOverrides& o) { o.grasp_choice = choice; });
  }
  for (const bool on : onOffList(cl, "table-check"))
    cell([on](ex::PolicyOverrides& o) { o.table_check = on; });
  if (std::string e = grid.validate(); !e.empty()) throw UsageError(e);
  return grid;
}

bool isTerminal(const std::ostream& s) {
  return s.rdbuf() == std::cerr.rdbuf() && isatty(STDERR_FILENO) == 1;
}

struct RunArgs {
  std::filesystem::path db;
  ex::SweepGrid grid;
  unsigned threads = 1;
  bool dry_run = false;
};

// Every check of the command line before anything runs; all errors are UsageErrors.
RunArgs parseRun(const CommandLine& cl) {
  try {
    RunArgs a;
    a.db = requiredString(cl, "db");
    a.grid = gridFrom(cl);
    a.threads = static_cast<unsigned>(intFlag(cl, "threads", 1, 1024)
                                          .value_or(static_cast<std::int64_t>(ex::defaultSweepThreads())));
    a.dry_run = hasSwitch(cl, "dry-run");
    return a;
  } catch (const UsageError&) {
    throw;
  } catch (const std::invalid_argument& e) {  // intFlag / doubleFlag name the flag
    throw UsageError(e.what());
  }
}

int runCommand(const CommandLine& cl, const ex::EpisodeFunction& episode, std::ostream& out,
               std::ostream& err, std::atomic<bool>* stop) {
  const RunArgs a = parseRun(cl);
  const ex::SweepGrid& grid = a.grid;
  const ex::SweepPlan plan = ex::SweepPlan::fromGrid(grid);

  // The plan is seed-major: the first seed of the first scene kind lists every cell once.
  std::vector<std::string> cells;
  for (const ex::EpisodeSpec& s : plan.specs)
    if (s.seed == grid.seed_start && s.scene_kind == plan.specs.front().scene_kind)
      cells.push_back(ex::cellLabel(s));
  const std::size_t kinds = plan.size() / (cells.size() * grid.seeds);
  const auto count = [](std::size_t n, const std::string& what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  const std::string shape = count(cells.size(), "cell") + " x " + count(kinds, "scene kind") +
                            " x " + count(grid.seeds, "seed");

  if (a.dry_run) {
    out << "plan: " << plan.size() << " episodes = " << shape << " (seeds " << grid.seed_start
        << ".." << grid.seed_start + grid.seeds - 1 << ")\n";
    out << "cells: " << joined(cells) << "\n";
    std::error_code ec;
    if (std::filesystem::exists(a.db, ec)) {
      const ex::ResultStore store(a.db, ex::ResultStore::Open::ExistingOnly);
      std::size_t stored = 0;
      for (const ex::EpisodeSpec& s : plan.specs) stored += store.contains(s) ? 1 : 0;
      out << "already in " << a.db.string() << ": " << stored << ", to run: " << plan.size() - stored
          << "\n";
    } else {
      out << a.db.string() << " does not exist yet: all " << plan.size() << " to run\n";
    }
    return kExitOk;
  }
  if (!episode) throw std::runtime_error("run: no episode function");

  ex::ResultStore store(a.db);
  ex::SweepOptions options;
  options.threads = a.threads;
  options.progress = &err;
  options.progress_is_terminal = isTerminal(err);
  options.stop = stop;
  out << "sweep " << plan.fingerprint() << ": " << plan.size() << " episodes (" << shape
      << ") into " << a.db.string() << " on " << a.threads << " threads\n";
  out.flush();
  const ex::SweepSummary s = ex::runSweep(plan, store, episode, options);

  out << "stored " << s.done << " new episodes, skipped " << s.skipped << " already stored, "
      << s.failed << " failed; the database holds " << store.size() << "\n";
  constexpr std::size_t kShownFailures = 10;
  for (std::size_t i = 0; i < s.failures.size() && i < kShownFailures; ++i) {
    const ex::SweepFailure& f = s.failures[i];
    err << "failed: cell '" << ex::cellLabel(f.spec) << "', scene "
        << sim::sceneKindName(f.spec.scene_kind) << ", seed " << f.spec.seed << ": " << f.error
        << "\n";
  }
  if (s.failures.size() > kShownFailures)
    err << "... and " << s.failures.size() - kShownFailures << " more failures\n";
  if (s.stopped) {
    out << "stopped: kept " << s.done << " finished episodes, " << s.not_started
        << " not started; run the same command again to resume\n";
    return kExitStopped;
  }
  if (s.failed > 0) {
    err << s.failed << " episodes failed and were not stored; rerun the command to retry them\n";
    return kExitFailed;
  }
  return kExitOk;
}

int reportCommand(const CommandLine& cl, std::ostream& out) {
  const std::filesystem::path db = requiredString(cl, "db");
  const std::filesystem::path dir = requiredString(cl, "out");
  const ex::ResultStore store(db, ex::ResultStore::Open::ExistingOnly);
  const std::vector<ex::EpisodeResult> results = store.all();
  ex::writeReportFiles(dir, results);
  out << "wrote " << (dir / "episodes.csv").string() << ", summary.csv, results.md, configs.json, rates.svg ("
      << results.size() << " episodes, " << ex::summarize(results).size() << " cells)\n";
  return kExitOk;
}

int statusCommand(const CommandLine& cl, std::ostream& out) {
  const std::filesystem::path db = requiredString(cl, "db");
  const ex::ResultStore store(db, ex::ResultStore::Open::ExistingOnly);
  const std::vector<ex::CellSummary> cells = ex::summarize(store.all());
  std::size_t total = 0;
  for (const ex::CellSummary& c : cells) total += c.n;
  out << db.string() << ": " << total << " episodes in " << cells.size() << " cells\n";
  std::size_t width = 4;
  for (const ex::CellSummary& c : cells) width = std::max(width, c.cell.size());
  const auto pad = [](std::string s, std::size_t w) {
    s.resize(std::max(s.size(), w), ' ');
    return s;
  };
  out << pad("scene", 13) << pad("cell", width + 2) << "      n  success    abort  failure\n";
  for (const ex::CellSummary& c : cells) {
    const auto num = [](std::size_t v) {
      std::string s = std::to_string(v);
      return std::string(s.size() < 9 ? 9 - s.size() : 0, ' ') + s;
    };
    out << pad(sim::sceneKindName(c.scene_kind), 13) << pad(c.cell, width) << num(c.n)
        << num(c.success.count) << num(c.abort.count) << num(c.grasp_failure.count) << "\n";
  }
  return kExitOk;
}

// Flags of each command (every command also takes --help).
const std::map<std::string, std::vector<std::string>>& commandFlags() {
  static const std::map<std::string, std::vector<std::string>> flags = {
      {"run", {"db", "episodes", "policies", "scenes", "seed-start", "threads", "quality",
               "stable-window", "ig-weight", "momentum", "views", "grasp-rules", "baseline-arms",
               "exec-check", "grasp-choices", "table-check", "criteria", "detectors", "presets"}},
      {"report", {"db", "out"}},
      {"status", {"db"}},
  };
  return flags;
}

std::atomic<std::atomic<bool>*> g_stop{nullptr};

void onStopSignal(int) {
  std::atomic<bool>* stop = g_stop.load();
  if (stop == nullptr || stop->exchange(true)) _exit(kExitStopped);  // the second Ctrl-C
  static const char kMsg[] =
      "\nstopping: running episodes finish and are kept, nothing new starts (Ctrl-C again to quit "
      "now)\n";
  if (write(STDERR_FILENO, kMsg, sizeof kMsg - 1) < 0) {
    // Nothing to do: no stderr to report to.
  }
}

}  // namespace

int runSweepCommand(const std::vector<std::string>& args, const experiments::EpisodeFunction& episode,
                    std::ostream& out, std::ostream& err, std::atomic<bool>* stop) {
  if (args.empty()) {
    err << kUsage;
    return kExitUsage;
  }
  if (args.front() == "--help" || args.front() == "help") {
    out << kUsage;
    return kExitOk;
  }
  const auto command = commandFlags().find(args.front());
  if (command == commandFlags().end()) {
    err << "unknown command '" << args.front() << "' (run, report, status)\n" << kUsage;
    return kExitUsage;
  }
  try {
    const std::vector<std::string> switches =
        command->first == "run" ? std::vector<std::string>{"help", "dry-run"} : std::vector<std::string>{"help"};
    CommandLine cl;
    try {
      cl = parseCommandLine(joinRepeatedOverrides(args), command->second, switches);
    } catch (const std::invalid_argument& e) {
      throw UsageError(command->first + ": " + e.what());
    }
    if (hasSwitch(cl, "help")) {
      out << kUsage;
      return kExitOk;
    }
    if (cl.command == "run") return runCommand(cl, episode, out, err, stop);
    if (cl.command == "report") return reportCommand(cl, out);
    return statusCommand(cl, out);
  } catch (const UsageError& e) {
    err << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailed;
  }
}

void installSweepSignalHandler(std::atomic<bool>& stop) {
  g_stop.store(&stop);
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace apm::app
