#include "apm/experiments/sweep_progress.hpp"

#include <algorithm>
#include <cmath>

#include "apm/experiments/number_format.hpp"

namespace apm::experiments {
namespace {
std::string twoDigits(long long v) {
  std::string s = std::to_string(v);
  if (s.size() < 2) s.insert(s.begin(), '0');
  return s;
}
}  // namespace

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 1e9) return "--";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return std::to_string(s) + "s";
  if (s < 3600) return std::to_string(s / 60) + "m" + twoDigits(s % 60) + "s";
  return std::to_string(s / 3600) + "h" + twoDigits((s % 3600) / 60) + "m";
}

std::string formatProgressLine(const SweepProgress& p, std::size_t bar_width) {
  const std::size_t ran = p.done + p.failed;
  const std::size_t reached = p.skipped + ran;
  const double fraction =
      p.planned == 0 ? 1.0 : std::min(1.0, static_cast<double>(reached) / static_cast<double>(p.planned));
  const auto filled = static_cast<std::size_t>(std::floor(fraction * static_cast<double>(bar_width)));
  std::string bar = "[";
  for (std::size_t i = 0; i < bar_width; ++i)
    bar += i < filled ? '=' : (i == filled ? '>' : ' ');
  bar += "]";

  const double minutes = p.elapsed_s / 60.0;
  const double per_min = minutes > 0.0 ? static_cast<double>(ran) / minutes : 0.0;
  const std::size_t remaining = p.planned > reached ? p.planned - reached : 0;
  const std::string eta =
      remaining == 0 ? "0s" : (per_min > 0.0 ? formatDuration(static_cast<double>(remaining) / per_min * 60.0) : "--");
  std::string line = bar + " " + std::to_string(reached) + "/" + std::to_string(p.planned) + "  " +
                     fixedDecimal(per_min, 1) + " ep/min  ETA " + eta;
  if (p.failed > 0) line += "  " + std::to_string(p.failed) + " failed";
  return line;
}

void ProgressPrinter::update(const SweepProgress& p, bool final) {
  const double min_interval_s = terminal_ ? 0.1 : 1.0;
  if (!final && printed_ && p.elapsed_s - last_s_ < min_interval_s) return;
  const std::string line = formatProgressLine(p);
  if (terminal_) {
    // Pad over the tail of a longer previous line.
    const std::size_t pad = last_width_ > line.size() ? last_width_ - line.size() : 0;
    out_ << '\r' << line << std::string(pad, ' ');
    if (final) out_ << '\n';
    last_width_ = line.size();
  } else {
    out_ << line << '\n';
  }
  out_.flush();
  printed_ = true;
  last_s_ = p.elapsed_s;
}

}  // namespace apm::experiments
