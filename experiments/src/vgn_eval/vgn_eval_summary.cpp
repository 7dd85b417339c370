#include "apm/experiments/vgn_eval_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "apm/experiments/statistics.hpp"

namespace apm::experiments {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t k, std::size_t n) {
  return n ? static_cast<double>(k) / static_cast<double>(n) : kNaN;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

VgnEvalSummaryRow summarize(VgnEvalDetector detector, int views,
                            const std::vector<VgnEvalRecord>& records) {
  VgnEvalSummaryRow row{.detector = detector, .views = views};
  std::vector<double> ms;
  for (const VgnEvalRecord& r : records) {
    if (r.detector != detector || r.views != views) continue;
    ++row.scenes;
    ms.push_back(r.detection_ms);
    if (r.outcome != VgnEvalOutcome::NoGrasp) ++row.with_grasp;
    if (r.outcome == VgnEvalOutcome::Success) ++row.successes;
    if (r.reference_success) ++row.reference_successes;
    if (r.outcome == VgnEvalOutcome::Slipped) ++row.slipped;
    if (r.outcome == VgnEvalOutcome::Collided) ++row.collided;
    if (r.outcome == VgnEvalOutcome::Missed) ++row.missed;
  }
  row.mean_detection_ms = meanStd(ms).mean;
  row.p50_detection_ms = median(ms);
  return row;
}

}  // namespace

double VgnEvalSummaryRow::successRate() const { return ratio(successes, scenes); }
double VgnEvalSummaryRow::successRateWithGrasp() const { return ratio(successes, with_grasp); }
double VgnEvalSummaryRow::noGraspRate() const { return ratio(scenes - with_grasp, scenes); }
double VgnEvalSummaryRow::referenceSuccessRate() const { return ratio(reference_successes, scenes); }

std::vector<VgnEvalSummaryRow> summarizeVgnEval(const VgnEvalConfig& config,
                                                const std::vector<VgnEvalRecord>& records) {
  std::vector<VgnEvalSummaryRow> rows;
  for (const int views : config.view_counts)
    for (const VgnEvalDetector detector : config.detectors)
      rows.push_back(summarize(detector, views, records));
  return rows;
}

namespace {

// "62.5% [52.1, 71.9]": the rate k/n with its 95% Wilson interval; "-" without cases.
std::string rateCell(std::size_t k, std::size_t n) {
  if (n == 0) return "-";
  const Interval ci = wilsonInterval(k, n);
  char text[48];
  std::snprintf(text, sizeof text, "%5.1f%% [%4.1f, %5.1f]", 100.0 * ratio(k, n), 100.0 * ci.lo,
                100.0 * ci.hi);
  return text;
}

}  // namespace

std::string formatVgnEvalTable(const std::vector<VgnEvalSummaryRow>& rows) {
  std::string out;
  char line[400];
  std::snprintf(line, sizeof line, "%-10s %5s %6s  %-22s  %-22s  %-22s  %-22s  %8s %8s  %s\n",
                "detector", "views", "scenes", "success (all scenes)", "success (with grasp)",
                "no grasp >= q_th", "reference criterion", "mean ms", "p50 ms",
                "failures: collided/slipped/missed");
  out.append(line);
  for (const VgnEvalSummaryRow& r : rows) {
    std::snprintf(line, sizeof line,
                  "%-10s %5d %6zu  %-22s  %-22s  %-22s  %-22s  %8.1f %8.1f  %zu/%zu/%zu\n",
                  vgnEvalDetectorName(r.detector), r.views, r.scenes,
                  rateCell(r.successes, r.scenes).c_str(),
                  rateCell(r.successes, r.with_grasp).c_str(),
                  rateCell(r.scenes - r.with_grasp, r.scenes).c_str(),
                  rateCell(r.reference_successes, r.scenes).c_str(), r.mean_detection_ms,
                  r.p50_detection_ms, r.collided, r.slipped, r.missed);
    out.append(line);
  }
  return out;
}

}  // namespace apm::experiments
