#pragma once
// The evaluation's file: format, commit, the configuration (seeds, kind, q_th, views, detectors,
// the weights' path and SHA-256, the whole protocol), the summary rows and every record. Grasp
// poses are world-frame T_W_G (our frame, what the judge executed), quaternions w first.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/experiments/vgn_eval_config.hpp"
#include "apm/experiments/vgn_eval_record.hpp"
#include "apm/experiments/vgn_eval_run.hpp"
#include "apm/experiments/vgn_eval_summary.hpp"

namespace apm::experiments {

[[nodiscard]] nlohmann::json toJson(const VgnEvalRecord& record);
[[nodiscard]] nlohmann::json toJson(const VgnEvalSummaryRow& row);
[[nodiscard]] nlohmann::json vgnEvalJson(const VgnEvalConfig& config, const VgnEvalRun& run,
                                         const std::vector<VgnEvalSummaryRow>& rows);

// Written to PATH.tmp and renamed; std::runtime_error naming the path when it cannot be.
void writeVgnEvalJson(const std::string& path, const nlohmann::json& doc);

}  // namespace apm::experiments
