#include "apm/experiments/report_svg.hpp"

#include <algorithm>
#include <array>
#include <set>

#include "apm/experiments/number_format.hpp"

namespace apm::experiments {
namespace {

// Layout in px.
constexpr double kLeft = 60.0;     // y axis labels
constexpr double kRight = 20.0;
constexpr double kTop = 50.0;      // title and legend
constexpr double kPlotH = 160.0;   // 0..100 %
constexpr double kPanelHead = 30.0;  // panel title above the plot
// Cell labels run down-right at 35 degrees below each group: about this much per character.
constexpr double kLabelDx = 5.2;
constexpr double kLabelDy = 3.7;
constexpr double kBarW = 14.0;
constexpr double kGroupGap = 22.0;
constexpr double kGroupW = 3.0 * kBarW + kGroupGap;

struct Series {
  const char* name;
  const char* colour;
  const RateEstimate CellSummary::*rate;
};
constexpr std::array<Series, 3> kSeries{{
    {"SR", "#2a9d8f", &CellSummary::success},
    {"AR", "#e9c46a", &CellSummary::abort},
    {"GFR", "#e76f51", &CellSummary::grasp_failure},
}};

std::string px(double v) { return fixedDecimal(v, 1); }

std::string escapeXml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string line(double x1, double y1, double x2, double y2, const char* style) {
  return "<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" + px(y2) +
         "\" " + style + "/>\n";
}

std::string text(double x, double y, const std::string& s, const std::string& attrs) {
  return "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\"" + (attrs.empty() ? "" : " " + attrs) + ">" +
         escapeXml(s) + "</text>\n";
}

}  // namespace

std::string ratesSvg(const std::vector<CellSummary>& cells) {
  std::set<sim::SceneKind> kinds;
  for (const CellSummary& c : cells) kinds.insert(c.scene_kind);
  std::size_t max_groups = 1;
  for (const sim::SceneKind k : kinds)
    max_groups = std::max<std::size_t>(
        max_groups, static_cast<std::size_t>(std::count_if(cells.begin(), cells.end(), [k](const CellSummary& c) {
          return c.scene_kind == k;
        })));
  std::size_t longest = 0;
  for (const CellSummary& c : cells) longest = std::max(longest, c.cell.size());
  const double label_w = kLabelDx * static_cast<double>(longest);
  const double panel_h = kPanelHead + kPlotH + 24.0 + kLabelDy * static_cast<double>(longest);
  const double width = std::max(
      420.0, kLeft + static_cast<double>(max_groups) * kGroupW + std::max(kRight, label_w - kGroupW / 2.0));
  const double height = kTop + static_cast<double>(std::max<std::size_t>(kinds.size(), 1)) * panel_h;

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + px(width) +
         "\" height=\"" + px(height) + "\" viewBox=\"0 0 " + px(width) + " " + px(height) +
         "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + px(width) + "\" height=\"" + px(height) +
         "\" fill=\"white\"/>\n";
  svg += text(kLeft, 20.0, "SR / AR / GFR (% of episodes, 95% Wilson interval)",
              "font-size=\"14\" font-weight=\"bold\"");
  for (std::size_t s = 0; s < kSeries.size(); ++s) {
    const double x = kLeft + static_cast<double>(s) * 70.0;
    svg += "<rect x=\"" + px(x) + "\" y=\"30.0\" width=\"12.0\" height=\"12.0\" fill=\"" +
           kSeries[s].colour + "\"/>\n";
    svg += text(x + 16.0, 40.0, kSeries[s].name, "");
  }
  if (cells.empty()) svg += text(kLeft, kTop + 20.0, "no episodes", "");

  double panel_top = kTop;
  for (const sim::SceneKind kind : kinds) {
    const double y0 = panel_top + kPanelHead + kPlotH;  // the 0 % line
    const auto y = [y0](double percent) { return y0 - kPlotH * std::clamp(percent, 0.0, 100.0) / 100.0; };
    svg += "<g class=\"panel\" id=\"" + std::string(sim::sceneKindName(kind)) + "\">\n";
    svg += text(kLeft, panel_top + 18.0, sceneSectionTitle(kind), "font-size=\"13\" font-weight=\"bold\"");
    for (int tick = 0; tick <= 100; tick += 25) {
      svg += line(kLeft, y(tick), width - kRight, y(tick), "stroke=\"#dddddd\"");
      svg += text(kLeft - 6.0, y(tick) + 4.0, std::to_string(tick) + "%", "text-anchor=\"end\"");
    }
    svg += line(kLeft, y(0.0), kLeft, y(100.0), "stroke=\"black\"");
    double group_x = kLeft + kGroupGap / 2.0;
    for (const CellSummary& c : cells) {
      if (c.scene_kind != kind) continue;
      for (std::size_t s = 0; s < kSeries.size(); ++s) {
        const RateEstimate& r = c.*(kSeries[s].rate);
        const double x = group_x + static_cast<double>(s) * kBarW;
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(y(r.percent)) + "\" width=\"" + px(kBarW - 2.0) +
               "\" height=\"" + px(y0 - y(r.percent)) + "\" fill=\"" + kSeries[s].colour +
               "\"><title>" + escapeXml(c.cell + " " + kSeries[s].name + " " + fixedDecimal(r.percent, 1) +
                                       "% [" + fixedDecimal(r.lo_percent, 1) + ", " +
                                       fixedDecimal(r.hi_percent, 1) + "], n=" + std::to_string(c.n)) +
               "</title></rect>\n";
        const double xm = x + (kBarW - 2.0) / 2.0;
        const char* err = "stroke=\"black\" stroke-width=\"1\"";
        svg += line(xm, y(r.lo_percent), xm, y(r.hi_percent), err);
        svg += line(xm - 3.0, y(r.lo_percent), xm + 3.0, y(r.lo_percent), err);
        svg += line(xm - 3.0, y(r.hi_percent), xm + 3.0, y(r.hi_percent), err);
      }
      const double label_x = group_x + 0.5 * kBarW;
      svg += text(label_x, y0 + 14.0, c.cell,
                  "transform=\"rotate(35 " + px(label_x) + " " + px(y0 + 14.0) + ")\"");
      group_x += kGroupW;
    }
    svg += "</g>\n";
    panel_top += panel_h;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace apm::experiments
