#pragma once
// Locale-independent number text for labels and exports (std::to_chars never reads the locale,
// so a German desktop cannot turn 0.7 into "0,7" in a cell label or a CSV).
#include <string>

namespace apm::experiments {

// Shortest text that parses back to the same double: 0.7 -> "0.7", 3.0 -> "3"; -0 -> "0".
[[nodiscard]] std::string shortestDecimal(double value);
// Fixed decimals: fixedDecimal(2.25, 1) -> "2.2" (round half to even, as printf).
[[nodiscard]] std::string fixedDecimal(double value, int decimals);

}  // namespace apm::experiments
