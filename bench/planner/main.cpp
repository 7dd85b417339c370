// bench_planner: every BENCHMARK() registered in bench/planner/*.cpp (IG, A*, grasp detection, ...)
// runs through Google Benchmark's usual flags; then the side-by-side summaries are printed
// (skipped when --benchmark_filter excludes them, e.g. --benchmark_filter=Astar): the IG summary
// with "IG" in the filter, the planning-step table with "PolicyStep".
#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

namespace apm::bench {
void printIgSummary();   // bench_ig.cpp: ours vs the per-ray reference, identical counts
void printStepTable();   // bench_policy.cpp: per-stage step times, 1 thread vs all threads
}  // namespace apm::bench

int main(int argc, char** argv) {
  std::string filter;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--benchmark_filter=", 0) == 0) filter = a.substr(19);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (filter.empty() || filter == "all" || filter.find("IG") != std::string::npos)
    apm::bench::printIgSummary();
  if (filter.empty() || filter == "all" || filter.find("PolicyStep") != std::string::npos)
    apm::bench::printStepTable();
  std::fflush(stdout);
  return 0;
}
