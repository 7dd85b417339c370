// actpermoma-vgn-eval: the grasp detectors' top grasps on scenes the training never saw, judged
// by our physics (a thin main over apm_vgn_eval; vgn_eval_run.hpp).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apm/experiments/vgn_eval_cli.hpp"
#include "apm/experiments/vgn_eval_json.hpp"
#include "apm/experiments/vgn_eval_run.hpp"
#include "apm/experiments/vgn_eval_summary.hpp"

int main(int argc, char** argv) {
  namespace ex = apm::experiments;
  try {
    const auto config = ex::parseVgnEvalArgs({argv + 1, argv + argc});
    if (!config) {
      std::cout << ex::vgnEvalUsage();
      return 0;
    }
    const ex::VgnEvalRun run = ex::runVgnEval(*config, std::cout);
    const std::vector<ex::VgnEvalSummaryRow> rows = ex::summarizeVgnEval(*config, run.records);
    ex::writeVgnEvalJson(config->out_path, ex::vgnEvalJson(*config, run, rows));
    std::cout << "\n" << ex::formatVgnEvalTable(rows) << "\n"
              << run.records.size() << " records in " << run.seconds << " s, written to "
              << config->out_path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "actpermoma-vgn-eval: " << e.what() << "\n";
    return 1;
  }
}
