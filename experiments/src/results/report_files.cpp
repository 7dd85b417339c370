#include "apm/experiments/report_files.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include "apm/experiments/report.hpp"
#include "apm/experiments/report_csv.hpp"
#include "apm/experiments/report_markdown.hpp"
#include "apm/experiments/report_provenance.hpp"
#include "apm/experiments/report_svg.hpp"

namespace apm::experiments {
namespace {

void writeFile(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << content;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
}

}  // namespace

void writeReportFiles(const std::filesystem::path& dir, const std::vector<EpisodeResult>& results) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir.string() + ": " + ec.message());
  const std::vector<CellSummary> cells = summarize(results);
  writeFile(dir / "episodes.csv", episodesCsv(results));
  writeFile(dir / "summary.csv", summaryCsv(cells));
  const Provenance provenance = provenanceOf(results);
  writeFile(dir / "results.md", markdownReport(cells) + provenanceMarkdown(provenance));
  writeFile(dir / "configs.json", provenanceConfigsJson(provenance));
  writeFile(dir / "rates.svg", ratesSvg(cells));
}

}  // namespace apm::experiments
