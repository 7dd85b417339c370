#include "apm/experiments/report_markdown.hpp"

#include <cmath>
#include <set>

#include "apm/experiments/number_format.hpp"
#include "apm/experiments/paper_tables.hpp"

namespace apm::experiments {
namespace {

const char* kDash = "–";

std::string escapeCell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string row(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& c : cells) line += " " + c + " |";
  return line + "\n";
}

std::string rateText(const RateEstimate& r) {
  return fixedDecimal(r.percent, 1) + " [" + fixedDecimal(r.lo_percent, 1) + ", " +
         fixedDecimal(r.hi_percent, 1) + "]";
}

std::string meanStdText(const MeanStd& m) {
  if (!std::isfinite(m.mean)) return kDash;
  return fixedDecimal(m.mean, 2) + " ± " + (std::isfinite(m.std) ? fixedDecimal(m.std, 2) : kDash);
}

std::vector<std::string> paperColumns(const PaperRow& p) {
  return {std::string(p.approach) + " (" + p.table + ")", fixedDecimal(p.sr, 1),
          fixedDecimal(p.ar, 1), fixedDecimal(p.gfr, 1),
          fixedDecimal(p.d_mean, 2) + " ± " + fixedDecimal(p.d_std, 2),
          fixedDecimal(p.v_mean, 2) + " ± " + fixedDecimal(p.v_std, 2)};
}

bool sameNumbers(const PaperRow& a, const PaperRow& b) {
  return a.sr == b.sr && a.ar == b.ar && a.gfr == b.gfr && a.d_mean == b.d_mean &&
         a.d_std == b.d_std && a.v_mean == b.v_mean && a.v_std == b.v_std;
}

void section(std::string& md, sim::SceneKind kind, const std::vector<const CellSummary*>& cells) {
  md += "\n## " + std::string(sceneSectionTitle(kind)) + "\n\n";
  md += row({"Approach", "n", "SR (%) ↑", "AR (%) ↓", "GFR (%) ↓", "d_total (m) ↓", "v_total ↓",
             "Paper row", "SR", "AR", "GFR", "d_total", "v_total"});
  md += "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
  for (const CellSummary* c : cells) {
    std::vector<std::string> ours = {escapeCell(c->cell), std::to_string(c->n),
                                     rateText(c->success), rateText(c->abort),
                                     rateText(c->grasp_failure), meanStdText(c->base_distance_m),
                                     meanStdText(c->views)};
    // Every paper row for the cell; a repeat with the same numbers (Table I restates Table II's
    // hard-grasp row) is shown once.
    std::vector<PaperRow> refs;
    for (const PaperRow& p : paperRowsFor(c->cell, kind)) {
      bool repeat = false;
      for (const PaperRow& q : refs) repeat = repeat || sameNumbers(p, q);
      if (!repeat) refs.push_back(p);
    }
    if (refs.empty()) {
      for (int i = 0; i < 6; ++i) ours.emplace_back(kDash);
      md += row(ours);
      continue;
    }
    for (std::size_t i = 0; i < refs.size(); ++i) {
      std::vector<std::string> line = i == 0 ? ours : std::vector<std::string>{"″", "", "", "", "", "", ""};
      for (std::string& s : paperColumns(refs[i])) line.push_back(std::move(s));
      md += row(line);
    }
  }

  md += "\nOutcomes and timing:\n\n";
  std::vector<std::string> header = {"Approach"};
  for (std::size_t o = 0; o < kOutcomeCount; ++o) header.emplace_back(toString(static_cast<EpisodeOutcome>(o)));
  header.emplace_back("plan ms/step");
  header.emplace_back("wall s/episode");
  md += row(header);
  md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const CellSummary* c : cells) {
    std::vector<std::string> line = {escapeCell(c->cell)};
    for (const std::size_t count : c->outcomes) line.push_back(std::to_string(count));
    line.push_back(fixedDecimal(c->plan_ms_per_step, 1));
    line.push_back(fixedDecimal(c->wall_s_mean, 1));
    md += row(line);
  }
}

}  // namespace

std::string markdownReport(const std::vector<CellSummary>& cells) {
  std::size_t episodes = 0;
  for (const CellSummary& c : cells) episodes += c.n;
  std::string md = "# ActPerMoMa reproduction: results\n\n";
  md += std::to_string(episodes) + " episodes in " + std::to_string(cells.size()) +
        " cells (policy and hyperparameter overrides per scene kind).\n";
  md += "SR, AR, GFR: % of episodes, [95% Wilson interval]. d_total (m), v_total: mean ± sample "
        "std. Paper rows: Table II (comparison with baselines) and Table I (ablations and "
        "hyperparameters, complex scenes; defaults [†] Quality=0.8, StableGrasp=1, "
        "IGweight=0.2, momentum=800).\n";
  std::set<sim::SceneKind> kinds;
  for (const CellSummary& c : cells) kinds.insert(c.scene_kind);
  for (const sim::SceneKind kind : kinds) {
    std::vector<const CellSummary*> of_kind;
    for (const CellSummary& c : cells)
      if (c.scene_kind == kind) of_kind.push_back(&c);
    section(md, kind, of_kind);
  }
  return md;
}

}  // namespace apm::experiments
