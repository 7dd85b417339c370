#pragma once
// The progress line of a sweep: "[=====>    ] 123/500  2.1 ep/min  ETA 3m02s".
// On a terminal it is redrawn in place with \r (at most 10 times a second); into a file or pipe
// it is printed as plain lines, at most one per second, so logs stay readable.
#include <cstddef>
#include <ostream>
#include <string>

namespace apm::experiments {

struct SweepProgress {
  std::size_t planned = 0;  // specs in the plan
  std::size_t skipped = 0;  // already in the store when the sweep started
  std::size_t done = 0;     // finished and stored by this run
  std::size_t failed = 0;   // threw (not stored) in this run
  double elapsed_s = 0.0;   // since this run started
};

// "3m02s", "42s", "1h05m"; "--" for a negative or non-finite duration.
[[nodiscard]] std::string formatDuration(double seconds);
// The bar counts skipped + done + failed of planned; the rate and ETA use this run's episodes only.
[[nodiscard]] std::string formatProgressLine(const SweepProgress& p, std::size_t bar_width = 20);

class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& out, bool terminal) : out_(out), terminal_(terminal) {}
  // Prints when the throttle allows (elapsed_s is the clock); `final` always prints and ends
  // the line.
  void update(const SweepProgress& p, bool final = false);

 private:
  std::ostream& out_;
  bool terminal_;
  bool printed_ = false;
  double last_s_ = 0.0;
  std::size_t last_width_ = 0;
};

}  // namespace apm::experiments
